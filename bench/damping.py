"""The damping conventions of pair_style jkr/rolling (damping hertz | contact) on the reference
pair of the doc page (two 10 um spheres, E* = 1e8 Pa, gamma = 0.01 J/m^2, rho = 2500, e = 0.3):
the sticking velocity and e(v0) from LAMMPS (examples/collision/collision.in), beside an
independent integration of the paper's eqs. 10-16 (jkrflow.theory.damped_collision).

    PYTHONPATH=python /usr/bin/python3 bench/damping.py [--e 0.3]
"""
import argparse
import tempfile

from jkrflow import collision, theory


def lammps_sticking_velocity(workdir, damping, e, lo, hi, rtol=2e-3):
    """Bisection on LAMMPS runs between a sticking lo and a rebounding hi."""
    k = 0
    while hi - lo > rtol * lo:
        mid = 0.5 * (lo + hi)
        k += 1
        stuck = collision.run_collision(mid, f"{workdir}/vs{damping}{k}", e=e, damping=damping, tend=2e-5)["stuck"]
        lo, hi = (mid, hi) if stuck else (lo, mid)
    return 0.5 * (lo + hi)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--e", type=float, default=0.3)
    a = ap.parse_args()
    R, E, meff, v_undamped = collision.material_scales(**collision.DEFAULTS)
    gamma = collision.DEFAULTS["gamma"]
    ratios = (1.1, 1.5, 2.0, 4.0)
    print(f"e = {a.e}; undamped v_s = {v_undamped:.4f} m/s")
    print("| damping | v_s theory (m/s) | v_s LAMMPS (m/s) | " + " | ".join(f"e at {q} v_s: theory / LAMMPS" for q in ratios) + " |")
    with tempfile.TemporaryDirectory() as tmp:
        for damping in ("hertz", "contact"):
            vs = theory.damped_sticking_velocity(R, E, gamma, meff, a.e, damping)
            vl = lammps_sticking_velocity(tmp, damping, a.e, 0.9 * vs, 1.1 * vs)
            cells = []
            for q in ratios:
                et = theory.damped_collision(R, E, gamma, meff, a.e, damping, q * vs)
                el = collision.run_collision(q * vs, f"{tmp}/{damping}{q}", e=a.e, damping=damping, tend=2e-5)["e"]
                cells.append(f"{et:.4f} / {el:.4f}")
            print(f"| {damping} | {vs:.4f} | {vl:.4f} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
