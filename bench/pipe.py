"""Wall time per t+ of the coupled pipe: the demo case (python/jkrflow/pipe_demo.py: 67 584 cells,
3 000 particles) split into DEM, CFD solve and coupling, from a short run (spin-up 0.3 t+ on 2 CFD
ranks, then TPLUS coupled on 1 DEM + 1 CFD rank), and the paper's medium case (Table 1: 4.9M cells,
48 000 particles) extrapolated from it:

  DEM:  the demo's cost per particle-step x 48 000 particles x 80 000 steps per t+ (the DEM cost is
        linear in the particles at this dilution: the fluid force dominates, contacts are rare);
  CFD:  the demo's cost per cell-step x 4.9M cells x 160 steps per t+, times 1.9 (the growth of the
        cost per cell-step from 150k to 1.2M cells measured in reference runs of these settings: GAMG
        iterations grow with the mesh);
  coupling: the demo's per particle and per exchange costs scaled by particles.

    PYTHONPATH=python /usr/bin/python3 bench/pipe.py [OUT]    (env TPLUS=0.5; JKRFLOW_* as the tests)
Writes OUT/pipe.md (default bench/results)."""
import datetime
import os
import pathlib
import re
import sys
import tempfile

REPO = pathlib.Path(__file__).resolve().parents[1]
for var, path in (("JKRFLOW_LMP", "build/deps/lammps-build/lmp"), ("JKRFLOW_PLUGIN", "build/jkrflow.so"),
                  ("JKRFLOW_LESDEMFOAM", "build/bin/lesDemFoam")):
    os.environ.setdefault(var, str(REPO / path))
from jkrflow import pipe_case, pipe_demo, pipe_mesh   # noqa: E402

MEDIUM_CELLS, MEDIUM_PARTICLES, CELL_COST_GROWTH = pipe_mesh.PRESETS["medium"].cells, 48000, 1.9


def main():
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "bench" / "results"
    out.mkdir(parents=True, exist_ok=True)
    tplus = float(os.environ.get("TPLUS", "0.5"))
    with tempfile.TemporaryDirectory() as tmp:
        case = pathlib.Path(tmp) / "demo"
        pipe_demo.run_demo(case, spinup=0.3, tplus=tplus)
        log = (case / "log.run").read_text()
        loop = float(re.search(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps", log).group(1))
        nsteps = int(re.search(r"Loop time of [0-9.eE+-]+ on \d+ procs for (\d+) steps", log).group(1))
        m = re.search(r"jkrflow coupling: ([0-9.eE+-]+) exchanges, ([0-9.eE+-]+) s in them, of which "
                      r"([0-9.eE+-]+) s waiting for the CFD side and ([0-9.eE+-]+) s packing", log)
        nx, exch, wait, pack = map(float, m.groups())
        timing = (case / "cfd" / "jkrflow_timing.dat").read_text().split("\n")[1].split()
        _, _, locate, alpha, solve, sample = map(float, timing)
    p = pipe_case.physical(pipe_demo.DEMO_GROUPS)
    cells = pipe_demo.DEMO_MESH.cells
    dem = loop - exch
    coupling = exch - solve
    per_tplus = (pipe_case.CFD_PER_D_OVER_U * pipe_case.DEM_PER_CFD) / nsteps   # runs per t+
    demo = {"DEM": dem * per_tplus, "CFD": solve * per_tplus, "coupling": coupling * per_tplus}
    dem_ps = dem / (nsteps * p["n_p"])
    cfd_cs = solve / (nx * cells)
    medium = {"DEM": dem_ps * MEDIUM_PARTICLES * pipe_case.CFD_PER_D_OVER_U * pipe_case.DEM_PER_CFD,
              "CFD": cfd_cs * MEDIUM_CELLS * CELL_COST_GROWTH * pipe_case.CFD_PER_D_OVER_U,
              "coupling": coupling * per_tplus * MEDIUM_PARTICLES / p["n_p"]}
    rows = [f"| demo ({cells} cells, {p['n_p']} particles), measured | {sum(demo.values()):.0f} | "
            + " | ".join(f"{demo[k]:.0f}" for k in ("DEM", "CFD", "coupling")) + " |",
            f"| paper's medium ({MEDIUM_CELLS} cells, {MEDIUM_PARTICLES} particles), extrapolated | "
            f"{sum(medium.values()):.0f} | " + " | ".join(f"{medium[k]:.0f}" for k in ("DEM", "CFD", "coupling")) + " |"]
    text = (f"# Coupled pipe: wall time per t+ = tU/D ({datetime.date.today()}; 1 DEM + 1 CFD rank; "
            f"from {nsteps} DEM steps = {nx:.0f} exchanges)\n\n"
            f"DEM {dem_ps * 1e9:.0f} ns per particle-step; CFD solve {cfd_cs * 1e6:.2f} us per cell-step; "
            f"coupling (locate {locate:.2f} s, alpha_f {alpha:.2f} s, sampling {sample:.2f} s, pack/route {pack:.2f} s, "
            f"the rest messages) {coupling:.2f} s of {loop:.1f} s.\n\n"
            "| case | total [s per t+] | DEM | CFD solve | coupling |\n|---|---|---|---|---|\n" + "\n".join(rows) + "\n")
    (out / "pipe.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
