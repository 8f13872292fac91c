"""Head-on collision of two adhesive spheres in LAMMPS (examples/collision/collision.in), and a
sweep of impact speeds plotted against JKR theory.

    /usr/bin/python3 -m jkrflow.collision --out results/collision
"""
import argparse
import pathlib
import sys

from . import lammps, theory

INPUT = lammps.REPO / "examples" / "collision" / "collision.in"

DEFAULTS = dict(d=1.0e-5, rho=2500.0, E=2.0e8, nu=0.0, e=1.0, gamma=0.01, mu=0.3, hyst=0.5, reduce=1.0, damping="hertz",
                normal="jkr")


def material_scales(d, rho, E, nu, gamma, reduce=1.0, **_):
    """Effective radius, modulus and mass of two equal spheres, and their sticking velocity; with a
    stiffness reduction factor, the reduced modulus and surface energy the pair style uses."""
    R = d / 4.0
    Eeff = theory.effective_modulus(reduce * E, nu, reduce * E, nu)
    gamma = gamma * reduce ** 0.4
    meff = theory.sphere_mass(d, rho) / 2.0
    return R, Eeff, meff, theory.sticking_velocity(R, Eeff, gamma, meff)


def run_collision(v0, workdir, dt=1.0e-9, tend=6.0e-6, vt=0.0, **material):
    """Run one collision (vt: relative tangential speed of an oblique impact); return dict(e,
    stuck, vt (after), loop_time [s], steps, output). e is vrel_after / v0."""
    params = dict(DEFAULTS, **material)
    out = lammps.run(INPUT.read_text(), workdir,
                     variables=dict(params, v0=v0, vt=vt, dt=dt, tend=tend))
    res = lammps.results(out)
    if not res:
        raise RuntimeError(f"collision: no JKRFLOW_RESULT line in the output of {workdir}")
    # A JKR contact holds in tension down to a gap of deltaC: a stuck pair oscillates inside it
    # (undamped), a rebounded pair is beyond it and moving apart. Other laws let go at contact.
    R, E, _, _ = material_scales(**params)
    g = params["gamma"] * params["reduce"] ** 0.4
    deltaC = theory.jkr_scales(R, E, g)[2] if g > 0 and params["normal"] == "jkr" else 0.0
    stuck = not (res["gap"] > deltaC and res["vrel"] > 0.0)
    loop = lammps.loop_time(out)
    start = lammps.results(out, tag="JKRFLOW_START")
    return dict(e=0.0 if stuck else res["vrel"] / v0, stuck=stuck, vt=res["vtrel"], loop_time=loop[0],
                steps=loop[1], output=out, L0=start["lorb"] + start["lspin"],
                L=res["lorb"] + res["lspin"], spin=res["lspin"])


def collide(v0, workdir, dt=1.0e-9, tend=6.0e-6, **material):
    """Run one collision; return (restitution, stuck)."""
    r = run_collision(v0, workdir, dt=dt, tend=tend, **material)
    return r["e"], r["stuck"]


def sweep(ratios, workroot, **material):
    """Collisions at v0 = ratio * v_s; rows of (v0/v_s, e measured, e theory, stuck)."""
    params = dict(DEFAULTS, **material)
    _, _, _, v_s = material_scales(**params)
    rows = []
    for k, q in enumerate(ratios):
        e, stuck = collide(q * v_s, pathlib.Path(workroot) / f"v{k:02d}", **params)
        rows.append((q, e, theory.undamped_restitution(q * v_s, v_s), stuck))
    return v_s, rows


def plot(rows, v_s, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    q = [r[0] for r in rows]
    fig, ax = plt.subplots(figsize=(5.5, 4))
    qq = [0.3 + 3.7 * k / 400 for k in range(401)]
    ax.plot(qq, [theory.undamped_restitution(x, 1.0) for x in qq], "k-",
            label=r"JKR theory $\sqrt{1 - v_s^2/v_0^2}$")
    ax.plot(q, [r[1] for r in rows], "o", mfc="none", color="C3", label="LAMMPS + jkr/rolling")
    ax.axvline(1.0, color="0.6", lw=0.8, ls="--")
    ax.set_xlabel(r"impact speed $v_0/v_s$")
    ax.set_ylabel("restitution coefficient $e$")
    ax.set_title(f"Undamped JKR head-on collision, $v_s$ = {v_s*1e3:.2f} mm/s", fontsize=10)
    ax.set_xlim(0.3, 4.0)
    ax.set_ylim(-0.03, 1.0)
    ax.legend(loc="lower right", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="results/collision", help="output folder (table, figure, LAMMPS runs)")
    ap.add_argument("--points", type=int, default=14, help="number of impact speeds")
    args = ap.parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    n = max(args.points, 2)
    ratios = [0.5 + 3.0 * k / (n - 1) for k in range(n)] + [0.8, 0.9, 0.99, 1.01, 1.05, 1.1]
    ratios.sort()
    v_s, rows = sweep(ratios, out / "runs")
    lines = ["# v0/v_s  e_lammps  e_theory  outcome   (undamped JKR, v_s = %.5f m/s)" % v_s]
    worst = 0.0
    for q, e, et, stuck in rows:
        lines.append(f"{q:7.3f}  {e:8.4f}  {et:8.4f}  {'stick' if stuck else 'rebound'}")
        if q >= 1.1:
            worst = max(worst, abs(e - et) / et)
    (out / "restitution.txt").write_text("\n".join(lines) + "\n")
    plot(rows, v_s, out / "restitution.png")
    print("\n".join(lines))
    print(f"largest relative error in e for v0/v_s >= 1.1: {100*worst:.2f} %")
    print(f"wrote {out/'restitution.txt'} and {out/'restitution.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
