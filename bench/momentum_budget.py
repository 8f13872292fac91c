"""Momentum budget of the explicit exchange against the fluid solver's iterations: the straddling
scene of tests/lammps/test_lesdemfoam_coupling.py (5 spheres across cells, the processor boundary
and the cyclic patches, moving through air at rest in the 1 mm periodic box of 8^3 cells, 500 DEM
steps, exchange every 10), with PISO at 1, 2, 3 and 6 pressure correctors and with PIMPLE iterated
to convergence in each step. The exchange hands the fluid exactly what the particles lost, so the
budget error

    max over the exchanges of |P_p + rho_f sum(alpha_f U V) - pressure impulse - P_0| / |P_0|

is what the pressure-velocity splitting leaves (round-off once converged). Also the run time.

    PYTHONPATH=python /usr/bin/python3 bench/momentum_budget.py [OUT]     (env as for the tests:
    JKRFLOW_LMP, JKRFLOW_PLUGIN, JKRFLOW_LESDEMFOAM; build/ by default)

Writes OUT/momentum_budget.md (default bench/results)."""
import datetime
import os
import pathlib
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parents[1]
for var, path in (("JKRFLOW_LMP", "build/deps/lammps-build/lmp"), ("JKRFLOW_PLUGIN", "build/jkrflow.so"),
                  ("JKRFLOW_LESDEMFOAM", "build/bin/lesDemFoam")):
    os.environ.setdefault(var, str(REPO / path))
sys.path.insert(0, str(REPO / "tests" / "lammps"))
import test_lesdemfoam_coupling as scene   # noqa: E402  (the test's scene and helpers)


def piso(n):
    return f"PIMPLE {{ nOuterCorrectors 1; nCorrectors {n}; nNonOrthogonalCorrectors 0; pRefCell 0; pRefValue 0; }}"


def main():
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "bench" / "results"
    out.mkdir(parents=True, exist_ok=True)
    variants = [(f"PISO, {n} correctors", piso(n)) for n in (1, 2, 3, 6)]
    variants.append(("PIMPLE to 1e-13 (<= 50 outer)", scene.CONVERGED))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for k, (name, pimple) in enumerate(variants):
            d = pathlib.Path(tmp) / f"v{k}"
            t0 = time.time()
            _, _, dat = scene.run(d, scene.STRADDLING, nsteps=500, velocity="velocity all set 0.5 0.2 0",
                                  pimple=pimple)
            wall = time.time() - t0
            p = scene.thermo(d)
            P0 = p[0][0]
            err = max(abs(p[int(r[0])][0] + r[6] - r[9] - P0) for r in dat if int(r[0]) in p) / P0
            exchanged = abs(dat[-1, 6]) / P0
            rows.append(f"| {name} | {err:.2e} | {exchanged:.3f} | {wall:.1f} |")
            print(rows[-1], flush=True)
    text = (f"# Explicit exchange: momentum budget against the fluid solver's iterations ({datetime.date.today()})\n\n"
            "| fluid solver | budget error / P0 | fluid momentum taken / P0 | run [s] |\n|---|---|---|---|\n"
            + "\n".join(rows) + "\n")
    (out / "momentum_budget.md").write_text(text)
    print(f"wrote {out / 'momentum_budget.md'}")


if __name__ == "__main__":
    main()
