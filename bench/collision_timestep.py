"""Error against run time for the DEM time step: undamped JKR head-on collisions of two 10 um
spheres (examples/collision/collision.in) at several time steps, measured against JKR theory.

    PYTHONPATH=python /usr/bin/python3 bench/collision_timestep.py [--out bench/results]

For each number of steps per Hertz collision time t_c (at v0 = v_s): the relative error of e at
v0/v_s = 1.1 and 2.0, the relative error of the sticking velocity found by bisection, and the
LAMMPS loop time of one collision (8 us simulated; LAMMPS start-up excluded). Writes collision_timestep.txt.
"""
import argparse
import pathlib
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "python"))
from jkrflow import collision, theory  # noqa: E402


def measured_sticking_velocity(dt, v_s, work, iters=14):
    lo, hi = 0.5 * v_s, 1.5 * v_s
    for k in range(iters):
        mid = 0.5 * (lo + hi)
        _, stuck = collision.collide(mid, work / f"b{k}", dt=dt, tend=8e-6)
        lo, hi = (mid, hi) if stuck else (lo, mid)
    return 0.5 * (lo + hi)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", default="bench/results")
    ap.add_argument("--steps", default="10,20,50,100,200,500", help="steps per collision time")
    args = ap.parse_args()
    R, E, meff, v_s = collision.material_scales(**collision.DEFAULTS)
    t_c = theory.hertz_collision_time(R, E, meff, v_s)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        for n in [int(s) for s in args.steps.split(",")]:
            dt = t_c / n
            errs, loops = [], []
            for q in (1.1, 2.0):
                r = collision.run_collision(q * v_s, work / f"n{n}q{q}", dt=dt, tend=8e-6)
                et = theory.undamped_restitution(q * v_s, v_s)
                errs.append(abs(r["e"] - et) / et)
                loops.append(r["loop_time"] / r["steps"] * (8e-6 / dt))
            wall = sum(loops) / len(loops)
            vs_err = abs(measured_sticking_velocity(dt, v_s, work / f"n{n}") - v_s) / v_s
            rows.append((n, dt, errs[0], errs[1], vs_err, wall))
            print(f"{n:5d} steps/t_c  dt={dt:.3e} s  err e(1.1)={errs[0]:.2e}  err e(2.0)={errs[1]:.2e}  "
                  f"err v_s={vs_err:.2e}  loop/run={wall*1e3:.2f} ms", flush=True)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    lines = [f"# undamped JKR head-on collision, t_c(Hertz, v_s) = {t_c:.4e} s, v_s = {v_s:.5f} m/s, 8 us simulated per run",
             "# steps_per_tc  dt[s]  rel_err_e(v0=1.1v_s)  rel_err_e(v0=2v_s)  rel_err_v_s(bisection resolution 3e-5)  LAMMPS_loop_time_per_8us[ms]"]
    lines += [f"{n:6d}  {dt:.4e}  {a:.3e}  {b:.3e}  {c:.3e}  {w*1e3:.2f}" for n, dt, a, b, c, w in rows]
    (out / "collision_timestep.txt").write_text("\n".join(lines) + "\n")
    print(f"wrote {out / 'collision_timestep.txt'}")


if __name__ == "__main__":
    main()
