"""What the momentum predictor's continuity correction (constant/demCouplingProperties
continuityCorrection yes|no: -Sp(ddt(alpha) + div(alpha phi), U) in UEqn) conserves, against the
fluid solver's iterations.

1. Momentum budget of the explicit exchange (Euler in time: the momentum of one time level is what
   it conserves): the straddling scene of tests/lammps/test_lesdemfoam_coupling.py (5 spheres
   across cells, the processor boundary and the cyclic patches, moving through air at rest in the
   1 mm periodic box of 8^3 cells, 500 DEM steps, exchange every 10), PISO at 1, 2, 3 and 6
   pressure correctors and PIMPLE iterated to convergence in each step. The exchange hands the
   fluid exactly what the particles lost, so the budget error
       max over the exchanges of |P_p + rho_f sum(alpha_f U V) - pressure impulse - P_0| / |P_0|
   is what the pressure-velocity splitting, and the correction's U (ddt(alpha) + div(alpha phi)),
   leave.
2. Uniformity: 216 spheres on a jittered lattice (phi = 0.05) carried by the uniform stream U0 = 1 m/s at its own
   velocity, without fluid forces, at the pipe case's settings (backward, PISO 2): the largest
   |U - U0|/U0 after 20 CFD steps. Uniform flow is the exact solution; what is left is the
   predictor's inconsistency with the particles' moving volume.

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


def last_u(d):
    from jkrflow import foam
    return foam.read_vector_field(foam.time_folders(d / "case")[-1] / "U")


def main():
    import numpy as np
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "bench" / "results"
    out.mkdir(parents=True, exist_ok=True)
    variants = [(f"PISO, {n} correctors", piso(n)) for n in (1, 2, 3, 6)]
    variants.append(("PIMPLE to 1e-13 (<= 50 outer)", scene.CONVERGED))
    rows = []
    rng = np.random.default_rng(7)
    n = 6                                    # a jittered 6^3 lattice: no two spheres touch
    d_bed = (6 * 0.05 / np.pi / n**3) ** (1 / 3) * scene.L
    hl = scene.L / n
    bed = [tuple((np.array([i, j, k]) + 0.5 + 0.3 * (rng.random(3) - 0.5)) * hl) + (d_bed,)
           for i in range(n) for j in range(n) for k in range(n)]
    with tempfile.TemporaryDirectory() as tmp:
        for corr in ("yes", "no"):
            props = f"continuityCorrection {corr};\n"
            for k, (name, pimple) in enumerate(variants):
                d = pathlib.Path(tmp) / f"{corr}{k}"
                t0 = time.time()
                _, _, dat = scene.run(d, scene.STRADDLING, nsteps=500, velocity="velocity all set 0.5 0.2 0",
                                      pimple=pimple, coupling="explicit", ddt="Euler", props=props)
                wall = time.time() - t0
                p = scene.thermo(d)
                P0 = p[0][0]
                err = max(abs(p[int(r[0])][0] + r[6] - r[9] - P0) for r in dat if int(r[0]) in p) / P0
                exchanged = abs(dat[-1, 6]) / P0
                rows.append(f"| {corr} | {name} | {err:.2e} | {exchanged:.3f} | {wall:.1f} |")
                print(rows[-1], flush=True)
        uni = []
        for corr in ("yes", "no"):
            d = pathlib.Path(tmp) / f"bed{corr}"
            scene.run(d, bed, U=(1, 0, 0), nsteps=200, velocity="velocity all set 1 0 0",
                      props=f"continuityCorrection {corr};\n", forces="drag none lift_shear no lift_rotation no torque no")
            dev = float(np.abs(last_u(d) - np.array([1.0, 0, 0])).max())
            uni.append(f"| {corr} | {dev:.2e} |")
            print(uni[-1], flush=True)
    text = (f"# The momentum predictor's continuity correction: what it conserves ({datetime.date.today()})\n\n"
            "Explicit exchange, Euler, the straddling scene:\n\n"
            "| continuityCorrection | fluid solver | budget error / P0 | fluid momentum taken / P0 | run [s] |\n"
            "|---|---|---|---|---|\n" + "\n".join(rows) + "\n\n"
            "A jittered bed (phi = 0.05) carried by the uniform stream, backward, PISO 2, 20 CFD steps:\n\n"
            "| continuityCorrection | max |U - U0| / U0 |\n|---|---|\n" + "\n".join(uni) + "\n")
    (out / "momentum_budget.md").write_text(text)
    print(f"wrote {out / 'momentum_budget.md'}")


if __name__ == "__main__":
    main()
