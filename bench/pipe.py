"""Wall time per t+ = tU/D of the coupled pipe, measured on the case itself: the demo (67 584
cells, 3 000 particles), or the paper's coarse (2.56M cells) or medium (4.9M cells) mesh with the
48 000 particles of its Table 2 (row 4 / row 11: St_e 3.2, eps 0.005, phi 1e-3, L = 4D).

Two coupled runs of A and B exchanges (each exchange: 500 DEM steps, then one CFD step) start from
the same prepared field (the time folders a run writes are removed before the next); their
difference is the cost of intervals A+1..B, free of the start (mesh read, GAMG set-up, the first
exchange) and of the final write. The big meshes start from the perturbed mean profile: their
first steps are a start-up transient (the pressure iterations fall over them), so take A past it. It is split by
phase: DEM steps, CFD solve, coupling (pack/route, locate, alpha_f + source, sampling, messages),
and projected to t+ = 100 (160 CFD steps per t+). Peak memory is the largest sum of the resident
sizes of lmp and lesDemFoam seen during the runs.

    PYTHONPATH=python /usr/bin/python3 bench/pipe.py [--mesh demo|coarse|medium] [--dem N] [--cfd M]
        [--exchanges A B] [--solvers fast|fast_pfinal0.05|study] [--scheme sequential|lagged] [--spinup T] [--keep DIR] [-o OUT]

The demo is spun up for T = 0.3 t+ on 2 CFD ranks first (single phase); the big meshes start
from the perturbed mean profile (jkrflow.pipe.flow), T = 0 (a spin-up of them is hours). Writes
OUT/pipe_MESH_DxC_SOLVERS.md (default bench/results) and prints it."""
import argparse
import datetime
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[1]
for var, path in (("JKRFLOW_LMP", "build/deps/lammps-build/lmp"), ("JKRFLOW_PLUGIN", "build/jkrflow.so"),
                  ("JKRFLOW_LESDEMFOAM", "build/bin/lesDemFoam")):
    os.environ.setdefault(var, str(REPO / path))
sys.path.insert(0, str(REPO / "python"))
from jkrflow import foam, lammps, pipe   # noqa: E402

CASES = {   # mesh name -> (groups, mesh, default spin-up t+)
    "demo": (pipe.demo.DEMO_GROUPS, pipe.demo.DEMO_MESH, 0.3),
    "coarse": (pipe.case.table2()[4][0], pipe.mesh.PRESETS["coarse"], 0.0),
    "medium": (pipe.case.table2()[11][0], pipe.mesh.PRESETS["medium"], 0.0),
}
STEPS_PER_TPLUS = pipe.case.CFD_PER_D_OVER_U


class PeakMemory(threading.Thread):
    """Largest sum of VmRSS over the processes named lmp or lesDemFoam, sampled every 0.5 s."""

    def __init__(self):
        super().__init__(daemon=True)
        self.peak, self.stop = 0, threading.Event()

    def run(self):
        while not self.stop.is_set():
            total = 0
            for status in pathlib.Path("/proc").glob("[0-9]*/status"):
                try:
                    text = status.read_text()
                except OSError:
                    continue
                name = re.search(r"^Name:\s*(\S+)", text, re.M)
                rss = re.search(r"^VmRSS:\s*(\d+) kB", text, re.M)
                if name and rss and name.group(1) in ("lmp", "lesDemFoam"):
                    total += int(rss.group(1)) * 1024
            self.peak = max(self.peak, total)
            self.stop.wait(0.5)


def prepare(case, groups, mesh, ncfd, spinup, env, solvers):
    """The case folder with its mesh, initial field and decomposition; returns pipe.case.physical."""
    t0 = time.time()
    p, _ = pipe.case.write_case(case, groups, mesh, ncfd=ncfd, tplus=0.0, spinup_plus=spinup, average_plus=0.0,
                                solvers=solvers)
    cfd = case / "cfd"
    pipe.flow.write_initial_field(case)
    control = cfd / "system" / "controlDict"
    # Binary output: the final write of a 4.9M-cell case in ascii takes minutes (it cancels out of
    # the difference, but is waited for twice).
    control.write_text(control.read_text().replace("writeFormat     ascii;", "writeFormat     binary;"))
    print(f"  mesh and initial field: {mesh.cells} cells ({time.time() - t0:.0f} s)", flush=True)
    if spinup > 0:
        pipe.case.decompose(cfd, 2)
        with open(cfd / "log.spinup", "w") as log:
            subprocess.run(["mpiexec", "-n", "2", os.environ["JKRFLOW_LESDEMFOAM"], "-case", str(cfd), "-parallel"],
                           stdout=log, stderr=subprocess.STDOUT, env=env, check=True)
        foam.run("reconstructPar", cfd, ["-latestTime"], log=cfd / "log.reconstructPar")
        shutil.rmtree(cfd / "processor0"), shutil.rmtree(cfd / "processor1")
        pipe.case.decompose(cfd, 1)
        print(f"  spin-up t+ = {spinup} on 2 CFD ranks ({time.time() - t0:.0f} s)", flush=True)
    if ncfd > 1:
        pipe.case.decompose(cfd, ncfd, latest=True)
        print(f"  decomposed for {ncfd} CFD ranks ({time.time() - t0:.0f} s)", flush=True)
    return p


def reset(cfd, start):
    """Back to the prepared field: remove the time folders after `start` (the solver starts from the
    latest one), in the case and in its processor folders."""
    for folder in [cfd] + sorted(cfd.glob("processor*")):
        for t in foam.time_folders(folder):
            if float(t.name) > float(start):
                shutil.rmtree(t)


def coupled(case, exchanges, ndem, env, start, scheme="sequential"):
    """One coupled run of `exchanges` exchanges from the prepared field; returns its totals (s)."""
    reset(case / "cfd", start)
    tplus = exchanges / STEPS_PER_TPLUS
    cmd = lammps.command("pipe.in", {"plugin": os.environ["JKRFLOW_PLUGIN"], "solver": os.environ["JKRFLOW_LESDEMFOAM"],
                                     "tplus": tplus, "scheme": scheme}, nprocs=ndem)
    t0 = time.time()
    proc = subprocess.run(cmd, cwd=case, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.time() - t0
    (case / f"log.run{exchanges}").write_text(proc.stdout)
    if proc.returncode != 0:
        raise SystemExit(f"bench/pipe.py: the coupled run failed ({proc.returncode}): see {case}/log.run{exchanges}\n"
                         + proc.stdout[-2000:])
    log = (case / "log.lammps").read_text()
    loop = float(re.search(r"Loop time of ([0-9.eE+-]+) on \d+ procs", log).group(1))
    m = re.search(r"jkrflow coupling: ([0-9.eE+-]+) exchanges, ([0-9.eE+-]+) s in them, of which "
                  r"([0-9.eE+-]+) s waiting for the CFD side and ([0-9.eE+-]+) s packing", log)
    nx, exch, wait, pack = map(float, m.groups())
    # The final corrector's local continuity error against the particles' volume source, both as
    # dt times the volume mean (lesDemFoam prints the source after the final corrector's report).
    pairs = re.findall(r"time step continuity errors : sum local = ([0-9.eE+-]+),[^\n]*\n"
                       r"particle volume source : sum local = ([0-9.eE+-]+)", proc.stdout)
    cont = [float(c) for c, _ in pairs]
    source = [float(v) for _, v in pairs]
    if not pairs:   # one-way (no volume source): every corrector's report
        cont = [float(c) for c in re.findall(r"time step continuity errors : sum local = ([0-9.eE+-]+)", proc.stdout)]
    timing = (case / "cfd" / "jkrflow_timing.dat").read_text().split("\n")[1].split()
    _, cwait, locate, alpha, solve, sample = map(float, timing)
    return {"exchanges": nx, "loop": loop, "exchange": exch, "wait": wait, "pack": pack, "cfd_wait": cwait,
            "locate": locate, "alpha": alpha, "solve": solve, "sample": sample, "wall": wall,
            "continuity": float(np.mean(cont)) if cont else float("nan"),
            "volume_source": float(np.mean(source)) if source else float("nan")}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--mesh", choices=sorted(CASES), default="demo")
    ap.add_argument("--dem", type=int, default=1, help="DEM (LAMMPS) ranks")
    ap.add_argument("--cfd", type=int, default=1, help="CFD (lesDemFoam) ranks")
    ap.add_argument("--exchanges", type=int, nargs=2, metavar=("A", "B"),
                    help="the two runs' exchanges (default: demo 4 24, else 2 6)")
    ap.add_argument("--solvers", choices=sorted(pipe.case.SOLVERS), default="fast",
                    help="the CFD linear solver settings (pipe.case.SOLVERS; default fast)")
    ap.add_argument("--scheme", choices=("sequential", "lagged"), default="sequential",
                    help="fix cfd/couple's coupling scheme (default sequential, the paper's)")
    ap.add_argument("--spinup", type=float, help="single-phase spin-up t+ before the runs (demo 0.3, else 0)")
    ap.add_argument("--keep", type=pathlib.Path, help="build the case in DIR/MESH and keep it; a later run with the "
                    "same --cfd and --solvers reuses it (default: a temporary folder)")
    ap.add_argument("-o", "--out", type=pathlib.Path, default=REPO / "bench" / "results")
    a = ap.parse_args(argv)
    A, B = a.exchanges or ((4, 24) if a.mesh == "demo" else (3, 8))
    if not 1 <= A < B:
        ap.error("--exchanges A B needs 1 <= A < B")
    groups, mesh, spinup = CASES[a.mesh]
    spinup = spinup if a.spinup is None else a.spinup
    env = dict(foam.environment(), **pipe.demo.MALLOC, **lammps.MPI_ENV)
    os.environ.update(lammps.MPI_ENV)
    a.out.mkdir(parents=True, exist_ok=True)
    tmp = None if a.keep else tempfile.TemporaryDirectory(prefix="jkrflow-pipe-bench-")
    case = (a.keep or pathlib.Path(tmp.name)) / a.mesh
    mem = PeakMemory()
    mem.start()
    print(f"bench/pipe.py: {a.mesh}, {a.dem} DEM + {a.cfd} CFD ranks, runs of {A} and {B} exchanges in {case}", flush=True)
    t0 = time.time()
    marker = case / f"prepared_for_{pipe.case.prepared_tag(a.cfd, a.solvers)}"   # holds the prepared field's time
    if a.keep and marker.exists():   # a kept case of the same decomposition and solvers: reused
        p = json.loads((case / "params.json").read_text())["physical"]
        print("  reusing the prepared case", flush=True)
    else:
        if case.exists():
            shutil.rmtree(case)
        p = prepare(case, groups, mesh, a.cfd, spinup, env, a.solvers)
        marker.write_text(foam.time_folders(case / "cfd")[-1].name + "\n")
    start = marker.read_text().split()[0]
    runs = {}
    for n in (A, B):
        runs[n] = coupled(case, n, a.dem, env, start, a.scheme)
        print(f"  {n} exchanges: loop {runs[n]['loop']:.1f} s (wall {runs[n]['wall']:.0f} s)", flush=True)
    mem.stop.set()
    mem.join()
    d = {k: (runs[B][k] - runs[A][k]) / (B - A) for k in runs[A] if k not in ("continuity", "volume_source")}
    dem = d["loop"] - d["exchange"]
    coupling = d["exchange"] - d["solve"]
    per_tplus = {"total": d["loop"] * STEPS_PER_TPLUS, "DEM": dem * STEPS_PER_TPLUS, "CFD": d["solve"] * STEPS_PER_TPLUS,
                 "coupling": coupling * STEPS_PER_TPLUS}
    days = per_tplus["total"] * 100 / 86400
    msgs = max(d["wait"] - (d["locate"] + d["alpha"] + d["solve"] + d["sample"]), 0.0)
    steps = p["steps_per_exchange"]
    text = (
        f"# Coupled pipe, {a.mesh} mesh, measured ({datetime.date.today()}; {a.dem} DEM + {a.cfd} CFD ranks on this "
        f"machine's {os.cpu_count()} cores)\n\n"
        f"{mesh.cells} cells, {p['n_p']} particles; from runs of {A} and {B} exchanges ({steps} DEM steps + 1 CFD step "
        f"each) from the same field, the difference divided by {B - A}; spin-up t+ {spinup}; CFD solvers "
        f"'{a.solvers}'; scheme {a.scheme}.\n"
        f"`PYTHONPATH=python /usr/bin/python3 bench/pipe.py --mesh {a.mesh} --dem {a.dem} --cfd {a.cfd} "
        f"--exchanges {A} {B} --solvers {a.solvers}" + (" --scheme lagged" if a.scheme == "lagged" else "") + "`\n\n"
        "| per | total | DEM steps | CFD solve | coupling |\n|---|---|---|---|---|\n"
        f"| interval [s] | {d['loop']:.2f} | {dem:.2f} | {d['solve']:.2f} | {coupling:.2f} |\n"
        f"| t+ [s] | {per_tplus['total']:.0f} | {per_tplus['DEM']:.0f} | {per_tplus['CFD']:.0f} | {per_tplus['coupling']:.0f} |\n\n"
        f"Projection to t+ = 100: **{days:.2f} days** ({per_tplus['total'] * 100 / 3600:.1f} h).\n"
        f"DEM {dem / (steps * p['n_p']) * 1e9:.0f} ns per particle-step; CFD solve {d['solve'] / mesh.cells * 1e6:.2f} us "
        f"per cell-step ({d['solve'] * a.cfd / mesh.cells * 1e6:.2f} core-us); coupling per interval: pack/route "
        f"{d['pack']:.3f} s, locate {d['locate']:.3f} s, alpha_f + source {d['alpha']:.3f} s, sampling {d['sample']:.3f} s, "
        f"other CFD-side work and messages {msgs:.3f} s; the DEM side waits {d['wait'] / d['loop'] * 100:.0f} % of the interval, the CFD side "
        f"{d['cfd_wait'] / d['loop'] * 100:.0f} %; coupling overhead {coupling / d['loop'] * 100:.1f} %.\n"
        + (f"Final pressure corrector: local continuity error {runs[B]['continuity']:.2e} against the particles' volume "
           f"source {runs[B]['volume_source']:.2e} (both dt times the volume mean, over the {B}-exchange run from "
           f"particles at rest: the source is still growing; ratio {runs[B]['continuity'] / max(runs[B]['volume_source'], 1e-300):.2g}).\n"
           if runs[B]["volume_source"] == runs[B]["volume_source"] else
           f"Local continuity error {runs[B]['continuity']:.2e} (no particle volume source: one-way).\n") +
        f"Peak memory (lmp + lesDemFoam resident): {mem.peak / 2**30:.1f} GiB. Set-up and both runs: "
        f"{time.time() - t0:.0f} s.\n"
        + ("Scheme lagged: the DEM steps and the CFD step overlap, so the split by phase does not add up (only the "
           "total is the cost).\n" if a.scheme == "lagged" else ""))
    tag = f"pipe_{a.mesh}_{a.dem}x{a.cfd}_{a.solvers}" + ("_lagged" if a.scheme == "lagged" else "")
    name = a.out / f"{tag}.md"
    name.write_text(text)
    (a.out / f"{tag}.json").write_text(json.dumps(
        {"mesh": a.mesh, "solvers": a.solvers, "scheme": a.scheme, "cells": mesh.cells, "particles": p["n_p"], "dem_ranks": a.dem, "cfd_ranks": a.cfd,
         "exchanges": [A, B], "runs": runs, "per_interval": d, "per_tplus": per_tplus, "days_to_tplus_100": days,
         "peak_memory_bytes": mem.peak}, indent=1) + "\n")
    print(text)
    if tmp:
        tmp.cleanup()


if __name__ == "__main__":
    main()
