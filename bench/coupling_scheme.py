"""The lagged coupling scheme against the paper's sequential one, on the demo pipe: error in the
agglomeration statistics and in the particles' momentum, against the wall time per t+.

Runs from the same spun-up field (bench/pipe.py's preparation of the demo: 67 584 cells, 3 000
particles released at rest, St_e 3.2, Ad 0.05), each T t+ on D DEM + C CFD ranks:
  sequential           the paper's scheme (fix cfd/couple scheme sequential), the reference;
  lagged               each interval sees the field one CFD step old (scheme lagged);
  sequential, nudged   the reference with start velocities of rms 1e-6 U (round-off-like: how fast
                       a tiny difference grows in this chaotic system);
  sequential, seed     the reference with the particles placed by another seed: the scatter
                       between realisations, which any statistic of one run carries.
For each: the particles' mean streamwise velocity <v_x>/U (their momentum over their mass, every
exchange), the fraction of particles in agglomerates, the mean agglomerate size and the number of
contacts (pipe.h5, every t+/10). The table gives each run's values at the end and its largest
difference from the reference over the run.

    PYTHONPATH=python /usr/bin/python3 bench/coupling_scheme.py [--tplus T] [--dem D] [--cfd C]
        [--keep DIR] [-o OUT]

Writes OUT/coupling_scheme_demo_DxC.md (default bench/results) and prints it."""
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
import time

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "bench"))
import pipe as pipe_bench   # noqa: E402  (bench/pipe.py: the demo's preparation)
from jkrflow import foam, h5, lammps, particles, pipe   # noqa: E402

VARIANTS = (("sequential", "sequential", 0.0, None), ("lagged", "lagged", 0.0, None),
            ("sequential, nudged", "sequential", 1e-6, None), ("sequential, seed 2019", "sequential", 0.0, 2019))
MOMENTUM = """variable    pvx equal vcm(all,x)
fix         pmom all print {every} "$(step) $(v_pvx:%.17g)" file particle_momentum.txt screen no
"""


def run_variant(base, work, name, scheme, nudge, seed, tplus, ndem, env, start, p, every):
    case = work / re.sub(r"\W+", "_", name)
    if case.exists():
        shutil.rmtree(case)
    shutil.copytree(base, case, symlinks=True)
    pipe_bench.reset(case / "cfd", start)
    U = p["U"]
    if seed is not None:   # another realisation: the particles placed as pipe.case places them
        R_wall = json.loads((case / "params.json").read_text())["R_wall"]
        x = particles.random_in_pipe(p["n_p"], p["d_p"], R_wall, p["L"], seed=seed)
        hb = 1.02 * p["R"]
        particles.write_data(case / "particles.data", x, p["d_p"], p["rho_p"], ((0.0, p["L"]), (-hb, hb), (-hb, hb)))
    text = (case / "pipe.in").read_text()
    text = text.replace("run         ${nsteps}", MOMENTUM.format(every=every) + "run         ${nsteps}")
    (case / "pipe.in").write_text(text)
    cmd = lammps.command("pipe.in", {"plugin": os.environ["JKRFLOW_PLUGIN"], "solver": os.environ["JKRFLOW_LESDEMFOAM"],
                                     "tplus": tplus, "scheme": scheme, "vinit": nudge * U}, nprocs=ndem)
    t0 = time.time()
    proc = subprocess.run(cmd, cwd=case, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.time() - t0
    (case / "log.run").write_text(proc.stdout)
    if proc.returncode != 0:
        raise SystemExit(f"bench/coupling_scheme.py: the {name} run failed: see {case}/log.run\n" + proc.stdout[-2000:])
    loop = float(re.search(r"Loop time of ([0-9.eE+-]+) on \d+ procs", (case / "log.lammps").read_text()).group(1))
    m = np.loadtxt(case / "particle_momentum.txt", comments="#")
    run = h5.load(case)
    s = run.stats
    return {"wall": wall, "loop": loop, "momentum_steps": m[:, 0].tolist(), "vx_over_U": (m[:, 1] / U).tolist(),
            "t_plus": run.t_plus().tolist(), "fraction": s["fraction_in_agglomerates"].tolist(),
            "mean_size": s["mean_size"].tolist(), "contacts": s["n_contacts"].tolist()}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tplus", type=float, default=4.0, help="coupled run length in t+ (default 4, the demo's)")
    ap.add_argument("--dem", type=int, default=1, help="DEM (LAMMPS) ranks (default 1)")
    ap.add_argument("--cfd", type=int, default=1, help="CFD (lesDemFoam) ranks (default 1)")
    ap.add_argument("--keep", type=pathlib.Path, help="build the case in DIR and keep it (reused when prepared)")
    ap.add_argument("-o", "--out", type=pathlib.Path, default=REPO / "bench" / "results")
    a = ap.parse_args(argv)
    groups, mesh, spinup = pipe_bench.CASES["demo"]
    env = dict(foam.environment(), **pipe.demo.MALLOC, **lammps.MPI_ENV)
    os.environ.update(lammps.MPI_ENV)
    tmp = None if a.keep else tempfile.TemporaryDirectory(prefix="jkrflow-scheme-bench-")
    work = a.keep or pathlib.Path(tmp.name)
    base = work / "demo"
    marker = base / f"prepared_for_{pipe.case.prepared_tag(a.cfd, 'fast')}"
    t0 = time.time()
    if marker.exists():
        p = json.loads((base / "params.json").read_text())["physical"]
    else:
        if base.exists():
            shutil.rmtree(base)
        p = pipe_bench.prepare(base, groups, mesh, a.cfd, spinup, env, "fast")
        marker.write_text(foam.time_folders(base / "cfd")[-1].name + "\n")
    start = marker.read_text().split()[0]
    U, every = p["U"], p["steps_per_exchange"]
    res = {}
    for name, scheme, nudge, seed in VARIANTS:
        res[name] = run_variant(base, work, name, scheme, nudge, seed, a.tplus, a.dem, env, start, p, every)
        print(f"  {name}: {res[name]['loop']:.1f} s", flush=True)
    ref = res["sequential"]
    rows = []
    for name, *_ in VARIANTS:
        r = res[name]
        n = min(len(r["vx_over_U"]), len(ref["vx_over_U"]))
        dv = np.abs(np.subtract(r["vx_over_U"][:n], ref["vx_over_U"][:n])).max()
        k = min(len(r["fraction"]), len(ref["fraction"]))
        df = np.abs(np.subtract(r["fraction"][:k], ref["fraction"][:k])).max()
        ds = np.abs(np.subtract(r["mean_size"][:k], ref["mean_size"][:k])).max()
        dc = np.abs(np.subtract(r["contacts"][:k], ref["contacts"][:k])).max()
        rows.append(f"| {name} | {r['loop'] / a.tplus:.1f} | {r['vx_over_U'][-1]:.6f} | {dv:.1e} | "
                    f"{r['fraction'][-1]:.4f} | {df:.4f} | {r['mean_size'][-1]:.3f} | {ds:.3f} | "
                    f"{r['contacts'][-1]:.0f} | {dc:.0f} |")
    text = (
        f"# Coupling schemes: lagged against sequential ({datetime.date.today()}; demo pipe, {a.dem} DEM + {a.cfd} CFD "
        f"ranks on this machine's {os.cpu_count()} cores)\n\n"
        f"{mesh.cells} cells, {p['n_p']} particles released at rest into the field spun up for t+ {spinup}; "
        f"each run t+ {a.tplus} ({int(round(a.tplus * pipe_bench.STEPS_PER_TPLUS))} exchanges of {every} DEM steps). "
        "Max |diff|: the largest difference from the sequential run over the run (<v_x>/U at every exchange, the "
        "agglomerate statistics every t+/10). 'nudged': the sequential run with start velocities of rms 1e-6 U (how "
        "fast a tiny difference grows); 'seed 2019': the particles placed by another seed (the scatter between "
        "realisations).\n"
        f"`PYTHONPATH=python /usr/bin/python3 bench/coupling_scheme.py --tplus {a.tplus} --dem {a.dem} --cfd {a.cfd}`\n\n"
        "| run | s per t+ | <v_x>/U at the end | max abs diff | fraction in agglomerates | max abs diff | mean size "
        "| max abs diff | contacts | max abs diff |\n|---|---|---|---|---|---|---|---|---|---|\n"
        + "\n".join(rows) + f"\n\nSet-up and runs: {time.time() - t0:.0f} s.\n")
    a.out.mkdir(parents=True, exist_ok=True)
    name = a.out / f"coupling_scheme_demo_{a.dem}x{a.cfd}"
    name.with_suffix(".md").write_text(text)
    name.with_suffix(".json").write_text(json.dumps(res) + "\n")
    print(text)
    if tmp:
        tmp.cleanup()


if __name__ == "__main__":
    main()
