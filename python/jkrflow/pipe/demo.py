"""The main job: a small coupled turbulent pipe case, start to figures, in about 10 minutes on 2 cores.

Re = 10 000 in a 2D-long periodic pipe of 67 584 cells (N_theta, N_r, N_x) = (96, 16, 32), which
sustains turbulence (coarser O-grids relaminarised in trial runs); 3 000 adhesive spheres
(eps = 0.01, St_e = 1, lambda = 500, Ad = 0.05, e = 0.3, phi = 1e-3). Stages, each printed:
  1. the case from the groups (jkrflow.pipe.case), the mesh, the initial field (jkrflow.pipe.flow);
  2. the single-phase spin-up on 2 CFD ranks (t+ = SPINUP);
  3. the coupled run, LAMMPS + lesDemFoam (t+ = TPLUS; LAMMPS prints t+ and the time left);
  4. the figures: agglomerate fraction and size against t+, C_r/C (jkrflow.plot) and the mean
     velocity profile against the law of the wall (jkrflow.pipe.stats).

    /usr/bin/python3 -m jkrflow.pipe.demo OUT [--spinup 8] [--tplus 4]   (the tools: JKRFLOW_LMP,
    JKRFLOW_PLUGIN, JKRFLOW_LESDEMFOAM, else this repository's build)
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys
import time

from jkrflow import foam, lammps, pipe

DEMO_GROUPS = pipe.case.Groups(Re=1e4, eps=0.01, St_e=1.0, lam=500.0, Ad=0.05, e=0.3, phi=1e-3, length_over_d=2.0)
DEMO_MESH = pipe.mesh.PipeMesh(96, 16, 32, length_over_d=2.0)
MALLOC = {"MALLOC_MMAP_MAX_": "0", "MALLOC_TRIM_THRESHOLD_": "17179869184", "MALLOC_TOP_PAD_": "268435456"}


def fidelity_line(flow, mesh):
    """What this run's flow is worth: Re_tau and U+ against the pipe DNS (pipe.stats' comparison),
    said plainly, with where the error of each mesh against its cost is measured."""
    d = flow.get("dns")
    window = flow["window_t_plus"]
    head = (f"flow fidelity of this {mesh.cells}-cell mesh (averaged over t+ = {window[0]:.1f} .. {window[1]:.1f} "
            f"only): Re_tau = {flow['re_tau']:.0f}")
    if not d:
        return head + " (no DNS reference at this Re)"
    log = d.get("U_plus_log_band_max_rel_error")
    return (head + f", {100 * d['re_tau_rel_error']:+.0f} % against the pipe DNS (Re_tau = {d['ref_re_tau']:.0f}); U+ "
            + (f"within {100 * log:.0f} % of the DNS" if log is not None and log == log else "not measured")
            + " over 30 < y+ < 0.3 Re_tau. The error and cost of each mesh: examples/pipe/README.md")


def stage(t0, text):
    print(f"[{time.time() - t0:6.0f} s] {text}", flush=True)


def run_demo(out, spinup=8.0, tplus=4.0, groups=DEMO_GROUPS, mesh=DEMO_MESH, cfd_ranks_spinup=2, vinit=0.0):
    """Run the demo into `out`; returns the LAMMPS thermo rows (step, t+, agglomerates, fraction,
    mean size, deposited, time left). vinit: random start velocities (rms per component, m/s)."""
    t0 = time.time()
    out = pathlib.Path(out)
    lmp, plugin, solver = lammps.lmp_executable(), lammps.plugin_path(), foam.solver_executable()
    stage(t0, f"case: {out}")
    _, text = pipe.case.write_case(out, groups, mesh, ncfd=1, tplus=tplus, title="jkrflow demo",
                                   spinup_plus=spinup, average_plus=0.0)
    print(text, flush=True)
    pipe.flow.write_initial_field(out)
    cfd = out / "cfd"
    env = dict(foam.environment(), **MALLOC, **lammps.MPI_ENV)
    stage(t0, f"spin-up: single-phase LES to t+ = {spinup} on {cfd_ranks_spinup} ranks")
    pipe.case.decompose(cfd, cfd_ranks_spinup, timeout=600)
    tau_e = pipe.case.physical(groups)["tau_e"]
    with open(cfd / "log.spinup", "w") as log:
        proc = subprocess.Popen(["mpiexec", "-n", str(cfd_ranks_spinup), solver, "-case", str(cfd), "-parallel"],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env, text=True)
        t1, shown = time.time(), 0
        for line in proc.stdout:
            log.write(line)
            if line.startswith("Time = "):
                tp = float(line.split()[2]) / tau_e
                if int(tp + 1e-9) > shown or tp >= spinup - 1e-9:
                    shown = int(tp + 1e-9)
                    left = (time.time() - t1) * (spinup - tp) / max(tp, 1e-12)
                    print(f"  spin-up t+ = {tp:5.2f}   time left {left:5.0f} s", flush=True)
        if proc.wait() != 0:
            raise SystemExit(f"jkrflow demo: the spin-up failed: see {cfd / 'log.spinup'}")
    foam.run("reconstructPar", cfd, ["-latestTime"], log=cfd / "log.reconstructPar")
    stage(t0, f"coupled run: t+ = {tplus} (LAMMPS 1 rank + lesDemFoam 1 rank)")
    # (fieldAverage starts at t+ = spinup: the mean profile of the figure is the coupled run's.)
    rows = []
    with open(out / "log.run", "w") as log:
        proc = subprocess.Popen(lammps.command("pipe.in", {"plugin": plugin, "solver": solver, "vinit": vinit}), cwd=out, env=env,
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        for line in proc.stdout:
            log.write(line)
            w = line.split()
            if len(w) == 7 and w[0].isdigit():   # thermo: step t+ agglomerates fraction size deposited left
                rows.append([float(v) for v in w])
                if len(rows) > 1 and int(rows[-1][1] * 10 + 1e-9) == int(rows[-2][1] * 10 + 1e-9):
                    continue   # print every 0.1 t+
                print(f"  t+ = {float(w[1]):6.3f}   agglomerates {float(w[2]):5.0f}   in agglomerates "
                      f"{float(w[3]):.4f}   mean size {float(w[4]):5.2f}   deposited {float(w[5]):.4f}   "
                      f"time left {float(w[6]):5.0f} s", flush=True)
        if proc.wait() != 0:
            raise SystemExit(f"jkrflow demo: the coupled run failed: see {out / 'log.run'}")
    stage(t0, "figures")
    subprocess.run([sys.executable, "-m", "jkrflow.plot", str(out)], check=True, env=dict(os.environ))
    subprocess.run([sys.executable, "-m", "jkrflow.pipe.stats", str(out)], check=True, env=dict(os.environ))
    print(fidelity_line(json.loads((out / "flow_stats.json").read_text()), mesh), flush=True)
    stage(t0, f"done: figures in {out}")
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(prog="jkrflow.pipe.demo", description=__doc__.split("\n\n")[0])
    ap.add_argument("out")
    ap.add_argument("--spinup", type=float, default=8.0, help="spin-up length in t+ (default 8)")
    ap.add_argument("--tplus", type=float, default=4.0, help="coupled run length in t+ (default 4)")
    a = ap.parse_args(argv)
    try:
        run_demo(a.out, a.spinup, a.tplus)
    except FileNotFoundError as err:
        raise SystemExit(str(err))


if __name__ == "__main__":
    main()
