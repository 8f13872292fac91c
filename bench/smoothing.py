"""Error against cost of lesDemFoam's smoothing of the particle fields (constant/demCouplingProperties
smoothing { width; steps; }): a lone sphere of d_p = 100 um in the 1 mm periodic box at 24^3 cells
(42 um: 2.4 cells per diameter; the pipe's wall cells against its particles), streaming fluid, BSO
drag, two-way (the scene of tests/lammps/test_lesdemfoam_coupling.py::_lone_particle). For each
filter width and number of backward-Euler steps: the drag coefficient k against the single-particle
3 pi mu d F(0, Re), the alpha_f the particle samples, and the time of the alpha_f + source stage per
exchange (jkrflow_timing.dat, 1 CFD rank; it holds the 5 scalar smoothing solves).

    PYTHONPATH=python /usr/bin/python3 bench/smoothing.py [OUT]     (env as for the tests:
    JKRFLOW_LMP, JKRFLOW_PLUGIN, JKRFLOW_LESDEMFOAM; build/ by default)

Writes OUT/smoothing.md (default bench/tables). About 2 minutes."""
import math
import os
import pathlib
import sys
import tempfile

REPO = pathlib.Path(__file__).resolve().parents[1]
for var, path in (("JKRFLOW_LMP", "build/deps/lammps-build/lmp"), ("JKRFLOW_PLUGIN", "build/jkrflow.so"),
                  ("JKRFLOW_LESDEMFOAM", "build/bin/lesDemFoam")):
    os.environ.setdefault(var, str(REPO / path))
sys.path.insert(0, str(REPO / "tests" / "lammps"))
import test_lesdemfoam_coupling as scene   # noqa: E402  (the test's scene and helpers)

from jkrflow import theory   # noqa: E402

D = 1e-4


def main():
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "bench" / "tables"
    out.mkdir(parents=True, exist_ok=True)
    rows = ["| width / d_p | steps | k / single-particle k | alpha_f at the particle | alpha + source per exchange (ms) |",
            "|---|---|---|---|---|"]
    grid = [(None, None)] + [(w, s) for w in (2, 3, 5, 8) for s in (1, 3, 6)]
    with tempfile.TemporaryDirectory() as tmp:
        for k, (w, steps) in enumerate(grid):
            d = pathlib.Path(tmp) / f"r{k}"
            r, _, _ = scene._lone_particle(d, None if w is None else w * D, steps=steps, nsteps=60)
            single = 3 * math.pi * scene.MU * D * theory.bso_drag(0.0, scene.RHO_F * abs(r["w"]) * D / (2 * scene.MU))
            timing = (d / "case" / "jkrflow_timing.dat").read_text().splitlines()[1].split()
            per = float(timing[3]) / int(timing[0]) * 1e3
            rows.append(f"| {'off' if w is None else w} | {steps or '-'} | {r['k'] / single:.3f} | {r['alpha']:.4f} | {per:.2f} |")
            print(rows[-1], flush=True)
    text = ("# lesDemFoam smoothing: a lone sphere larger than its cells\n\n"
            "Made by `PYTHONPATH=python /usr/bin/python3 bench/smoothing.py` (docstring: the scene). "
            "The single-particle drag is BSO at phi = 0; within 5 % needs alpha_f > 0.99 (BSO's dilute branch). "
            "Unsmoothed, the particle's cell is overfilled and alpha_f floored at alphaMin.\n\n"
            + "\n".join(rows) + "\n")
    (out / "smoothing.md").write_text(text)
    print(f"wrote {out / 'smoothing.md'}")


if __name__ == "__main__":
    main()
