#!/usr/bin/python3
"""Error of fix fluid/force's two drag integrations against the time step over the particle
response time, h = dt/tau_p, on single spheres with analytic answers:

  relaxation   released at rest in a uniform stream U: v = U (1 - e^{-t/tau_p}); the largest error
               of the full-step velocity over 5 tau_p (at least 3 steps), relative to U;
  terminal     settling under gravity in still fluid: v_t = g tau_p (Stokes), after 40 tau_p (at
               least 40 steps), relative;
  impulse      the interval average the coupler hands to the fluid against the particle's momentum
               gain over the relaxation run: N dt F_avg / (m (v_N - v_0)) - 1;
  spin         spin decay in still fluid, omega = omega_0 e^{-t/tau_r} (tau_r = 0.3 tau_p): the largest
               error over 5 tau_r relative to omega_0.

  PYTHONPATH=python /usr/bin/python3 bench/drag_integration.py [-o bench/tables/drag_integration.md]

About a minute on one core (accuracy only: no timings). The explicit scheme is refused at h >= 2
(the run's error is recorded).
"""
import argparse
import math
import pathlib
import sys
import tempfile

from jkrflow import lammps, theory

D, RHO_P, RHO_F, MU = 1e-5, 2500.0, 1.2, 1.8e-5
H = [0.01, 0.1, 0.5, 1.0, 1.9, 2.0, 5.0, 10.0, 100.0]

SCENE = lammps.preamble("-1 1 -1 1 -1 1", ghost_velocity=False) + """
create_atoms 1 single 0.0 0.0 0.0
set         type 1 diameter ${d}
set         type 1 density ${rho_p}
set         atom 1 omega ${w0} 0.0 0.0
timestep    ${dt}
fix         integrate all nve/sphere
${gravity}
fix         ff all fluid/force rho ${rho_f} mu ${mu} drag stokes lift_shear no lift_rotation no torque ${torque} &
            field uniform ${U} 0 0 drag_integration ${scheme} dt_fraction 1e9
variable    vx equal vx[1]
variable    vz equal vz[1]
compute     w all property/atom omegax
variable    wxa atom c_w
variable    wx equal v_wxa[1]
variable    favg equal F_ff[1][4]
thermo_style custom step time v_vx v_vz v_wx v_favg
thermo_modify format float %.17g
thermo      1
run         ${n}
"""


def scene(work, scheme, h, kind):
    tau = theory.response_time(D, RHO_P, MU)
    tau_r = theory.spin_response_time(D, RHO_P, MU)
    p = dict(d=D, rho_p=RHO_P, rho_f=RHO_F, mu=MU, scheme=scheme, w0=0.0, U=0.0, torque="no", gravity="")
    if kind == "relaxation":
        p.update(U=1.0, dt=h * tau, n=max(3, math.ceil(5 / h)))
    elif kind == "terminal":
        p.update(dt=h * tau, n=max(40, math.ceil(40 / h)), gravity="fix grav all gravity 9.81 vector 0 0 -1")
    else:   # spin: h is dt/tau_r
        p.update(w0=1000.0, torque="yes", dt=h * tau_r, n=max(3, math.ceil(5 / h)))
    text = SCENE.replace("${gravity}", p.pop("gravity"))
    try:
        out = lammps.run(text, pathlib.Path(work) / f"{scheme}_{kind}_{h:g}", p)
    except RuntimeError as exc:
        if "at least twice the shortest particle response time" in str(exc):
            return None
        raise
    rows = lammps.thermo_rows(out)
    m = theory.sphere_mass(D, RHO_P)
    if kind == "relaxation":
        err = max(abs(r[2] - (1.0 - math.exp(-r[1] / tau))) for r in rows[1:])
        last = rows[-1]
        impulse = last[5] * p["n"] * p["dt"] / (m * last[2]) - 1.0
        return err, impulse
    if kind == "terminal":
        vt = 9.81 * tau
        return (abs(-rows[-1][3] - vt) / vt,)
    return (max(abs(r[4] - 1000.0 * math.exp(-r[1] / tau_r)) / 1000.0 for r in rows[1:]),)


def fmt(x):
    return "refused" if x is None else f"{x:.2e}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--out", default="bench/tables/drag_integration.md")
    a = ap.parse_args(argv)
    lines = ["# fix fluid/force: drag integration error against h = dt/tau_p",
             "",
             f"Single {D * 1e6:g} um spheres, rho_p = {RHO_P:g}, in air (rho_f = {RHO_F}, mu = {MU}), Stokes drag "
             "(the scheme treats every law alike: k is the law's coefficient at the step's slip). Errors: relaxation "
             "and spin, the largest over the run relative to U or omega_0; terminal, relative; impulse, "
             "N dt F_avg / (m dv) - 1. Spin rows: h is dt/tau_r. Made by `PYTHONPATH=python /usr/bin/python3 "
             "bench/drag_integration.py`.",
             "",
             "| h | explicit: relaxation | terminal | impulse | spin | exponential: relaxation | terminal | impulse | spin |",
             "|---|---|---|---|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as work:
        for h in H:
            cells = []
            for scheme in ("explicit", "exponential"):
                rel = scene(work, scheme, h, "relaxation")
                ter = scene(work, scheme, h, "terminal")
                spin = scene(work, scheme, h, "spin")
                cells += [fmt(rel and rel[0]), fmt(ter and ter[0]), fmt(rel and rel[1]), fmt(spin and spin[0])]
            lines.append(f"| {h:g} | " + " | ".join(cells) + " |")
            print(lines[-1], flush=True)
    out = pathlib.Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(lines) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    sys.exit(main())
