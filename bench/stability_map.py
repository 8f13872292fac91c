"""Stability map of the extreme corners: for each scene, whether it runs, warns or stops with a named
error, and its invariants (energy never rising where nothing feeds it, momentum where the fluid is
coupled, no NaN anywhere). Every scene takes its values from the paper's groups
(jkrflow.pipe.case.physical: Re 10 000, eps 5e-3, and the St_e, lambda, Ad, phi of the row) at the
case's DEM step dt = D/(80 000 U) unless the row says otherwise.

  contacts   64 spheres at phi = 0.1 in a periodic box, random velocities of rms U/2, no fluid,
             e = 1, no hysteresis, friction 0.3: the total energy (translational, rotational, the
             contacts' stored energy) may only fall; lambda 5e2 .. 5e5, Ad 0 .. 0.64, at the case's
             step and at the collision-resolving step the pair style asks for
  drag       one sphere released in a uniform stream U, St_e 1e-6 .. 100, both drag integrations
  dense      216 spheres at phi = 0.1 in a uniform stream with BSO at alpha_f = 0.9
  wall       80 adhesive spheres pressed on the pipe wall (fix wall/jkr) by a wall-normal stream in
             the turbulent pipe profile, lambda 5e2 and 5e5, Ad 0.05 and 0.64
  coupled    16 spheres two-way coupled to the well-mixed stand-in fluid (JKRFLOW_MIXED_FLUID),
             St_e 0.01 and 100, phi 1e-4 and 0.1: particles + fluid momentum at every exchange

    PYTHONPATH=python /usr/bin/python3 bench/stability_map.py [-o bench/tables/stability_map.md]

(env as for the tests: JKRFLOW_LMP, JKRFLOW_PLUGIN, JKRFLOW_MIXED_FLUID; build/ by default). About
10 minutes on one core. The table is in doc/stability.md."""
import argparse
import math
import os
import pathlib
import re
import sys
import tempfile

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[1]
for var, path in (("JKRFLOW_LMP", "build/deps/lammps-build/lmp"), ("JKRFLOW_PLUGIN", "build/jkrflow.so"),
                  ("JKRFLOW_MIXED_FLUID", "build/tests/coupler_mixed_fluid_peer")):
    os.environ.setdefault(var, str(REPO / path))
sys.path.insert(0, str(REPO / "python"))

from jkrflow import lammps, pipe, theory   # noqa: E402

HEAD = lammps.preamble("${lo} ${hi} ${lo} ${hi} ${lo} ${hi}", "${boundary}") + """
${atoms}
set         type 1 diameter ${d}
set         type 1 density ${rho_p}
neighbor    ${skin} bin
pair_style  jkr/rolling
pair_coeff  * * E ${E} nu 0.3 e ${e} mu 0.3 gamma ${gamma} hysteresis ${hyst}
${velocity}
${fixes}
fix         integrate all nve/sphere
timestep    ${dt}
compute     erot all erotate/sphere
variable    etot equal ke+c_erot+pe
variable    v2 atom vx*vx+vy*vy+vz*vz
compute     v2max all reduce max v_v2
variable    vmax equal sqrt(c_v2max)
thermo_style custom step v_etot ke pe ${extra_thermo}
thermo_modify format float %.17g
thermo      ${every}
run         ${nsteps}
"""


def lattice(n_side, L, d, seed):
    rng = np.random.default_rng(seed)
    h = L / n_side
    jit = max(h - 1.05 * d, 0) / 2
    pts = [((i + 0.5) * h + rng.uniform(-jit, jit), (j + 0.5) * h + rng.uniform(-jit, jit),
            (k + 0.5) * h + rng.uniform(-jit, jit)) for i in range(n_side) for j in range(n_side) for k in range(n_side)]
    return "\n".join(f"create_atoms 1 single {x!r} {y!r} {z!r}" for x, y, z in pts)


def outcome(work, text, v):
    """(outcome, message, output): runs | warns | stops, the first warning or the error."""
    try:
        out = lammps.run(text, work, v, timeout=1800)
    except RuntimeError as exc:
        msg = re.search(r"ERROR[^:]*: (.*)", str(exc))
        return "stops", (msg.group(1).strip() if msg else str(exc)[-200:]), ""
    warns = [w for w in re.findall(r"WARNING: (.*)", out) if "Using 'neigh_modify every" not in w]
    return ("warns" if warns else "runs"), (warns[0] if warns else ""), out


def contact_scene(work, lam, Ad, resolved):
    g = pipe.case.Groups(St_e=1.0, lam=lam, Ad=Ad, phi=0.1)
    p = pipe.case.physical(g)
    d = p["d_p"]
    n_side = 4
    L = (n_side**3 * math.pi / 6 * d**3 / 0.1) ** (1 / 3)
    dt = p["dt_dem"]
    R, m = d / 4, theory.sphere_mass(d, p["rho_p"]) / 2
    E = theory.effective_modulus(p["E_p"], p["nu_p"], p["E_p"], p["nu_p"])
    t_c = theory.hertz_collision_time(R, E, m, 4.0 * p["U"])   # the fastest pairs: ~8 rms
    if resolved:
        dt = min(dt, t_c / 50)
    nsteps = int(round(10 * d / (0.5 * p["U"]) / dt))
    v = dict(boundary="p p p", lo=0.0, hi=L, d=d, rho_p=p["rho_p"], skin=0.3 * d, E=p["E_p"], e=1.0,
             gamma=p["gamma"], hyst=0.0, dt=dt, every=max(nsteps // 200, 1), nsteps=nsteps, extra_thermo="")
    text = HEAD.replace("${atoms}", lattice(n_side, L, d, 7)).replace(
        "${velocity}", f"velocity all create 1e-30 1 dist gaussian\n"
                       f"variable vx atom {0.5 * p['U']!r}*normal(0,1,11)\nvariable vy atom {0.5 * p['U']!r}*normal(0,1,12)\n"
                       f"variable vz atom {0.5 * p['U']!r}*normal(0,1,13)\nvelocity all set v_vx v_vy v_vz").replace("${fixes}", "")
    res, msg, out = outcome(work, text, v)
    if res == "stops":
        return res, msg, "", dt
    r = np.array(lammps.thermo_rows(out))
    e = r[:, 1]
    finite = np.all(np.isfinite(r))
    rise = (np.max(e) - e[0]) / e[0]
    return res, msg, f"energy rise {rise:.1e}{'' if finite else ', NaN'}", dt


def drag_scene(work, St_e, scheme):
    p = pipe.case.physical(pipe.case.Groups(St_e=St_e, lam=500.0, Ad=0.05))
    d = p["d_p"]
    L = 20 * d
    nsteps = max(int(min(5 * p["tau_p"], 0.01 * p["tau_e"]) / p["dt_dem"]), 20)
    v = dict(boundary="p p p", lo=0.0, hi=L, d=d, rho_p=p["rho_p"], skin=0.3 * d, E=p["E_p"], e=0.3,
             gamma=p["gamma"], hyst=0.0, dt=p["dt_dem"], every=max(nsteps // 50, 1), nsteps=nsteps,
             extra_thermo="v_vmax")
    fixes = (f"fix ff all fluid/force rho {p['rho_f']!r} mu {p['mu_f']!r} field uniform {p['U']!r} 0 0 "
             f"drag_integration {scheme}")
    text = HEAD.replace("${atoms}", f"create_atoms 1 single {L / 2!r} {L / 2!r} {L / 2!r}").replace(
        "${velocity}", "").replace("${fixes}", fixes)
    res, msg, out = outcome(work, text, v)
    if res == "stops":
        return res, msg, f"h = {p['dt_dem'] / p['tau_p']:.3g}"
    r = np.array(lammps.thermo_rows(out))
    vmax = np.max(r[:, 4])
    ok = np.all(np.isfinite(r)) and vmax <= p["U"] * (1 + 1e-9)
    return res, msg, f"h = {p['dt_dem'] / p['tau_p']:.3g}, v_max/U = {vmax / p['U']:.4f}{'' if ok else ' (overshoot or NaN)'}"


def dense_scene(work):
    p = pipe.case.physical(pipe.case.Groups(St_e=1.0, lam=500.0, Ad=0.64, phi=0.1))
    d = p["d_p"]
    n_side = 6
    L = (n_side**3 * math.pi / 6 * d**3 / 0.1) ** (1 / 3)
    nsteps = 20000
    v = dict(boundary="p p p", lo=0.0, hi=L, d=d, rho_p=p["rho_p"], skin=0.3 * d, E=p["E_p"], e=0.3,
             gamma=p["gamma"], hyst=0.5, dt=p["dt_dem"], every=1000, nsteps=nsteps, extra_thermo="v_vmax")
    fixes = (f"fix ff all fluid/force rho {p['rho_f']!r} mu {p['mu_f']!r} field shear {p['U'] / (20 * d)!r} {L / 2!r} "
             f"alpha 0.9")
    text = HEAD.replace("${atoms}", lattice(n_side, L, d, 5)).replace("${velocity}", "").replace("${fixes}", fixes)
    res, msg, out = outcome(work, text, v)
    if res == "stops":
        return res, msg, ""
    r = np.array(lammps.thermo_rows(out))
    return res, msg, "finite" if np.all(np.isfinite(r)) else "NaN"


def wall_scene(work, lam, Ad):
    p = pipe.case.physical(pipe.case.Groups(St_e=1.0, lam=lam, Ad=Ad))
    d = p["d_p"]
    R = 10 * d
    n = 80
    rng = np.random.default_rng(3)
    pts = []
    while len(pts) < n:   # on the wall: the centres at R - d/2 (touching), spread over x and the angle
        x, th = rng.uniform(0, 20 * d), rng.uniform(0, 2 * math.pi)
        q = (x, (R - 0.5 * d) * math.cos(th), (R - 0.5 * d) * math.sin(th))
        if all((q[0] - a) ** 2 + (q[1] - b) ** 2 + (q[2] - c) ** 2 > (1.05 * d) ** 2 for a, b, c in pts):
            pts.append(q)
    dt = p["dt_dem"]
    R_, m = d / 4, theory.sphere_mass(d, p["rho_p"]) / 2   # the pair's (shorter) collision, as the pair style checks
    t_c = theory.hertz_collision_time(R_, theory.effective_modulus(p["E_p"], p["nu_p"], p["E_p"], p["nu_p"]), m, 0.3 * p["U"])
    dt = min(dt, t_c / 50)
    nsteps = int(min(2 * p["tau_p"], 0.02 * p["tau_e"]) / dt)
    text = HEAD.replace("region      box block ${lo} ${hi} ${lo} ${hi} ${lo} ${hi}",
                        f"region      box block 0 {20 * d!r} {-R!r} {R!r} {-R!r} {R!r}")
    atoms = "\n".join(f"create_atoms 1 single {x!r} {y!r} {z!r}" for x, y, z in pts)
    # pressed on the wall: the stream's radial part pushes them out at U/10
    fixes = (f"fix wall all wall/jkr E {p['E_p']!r} nu 0.3 e 0.3 mu 0.3 gamma {p['gamma']!r} hysteresis 0.5 "
             f"cylinder x 0.0 0.0 {R!r}\n"
             f"fix ff all fluid/force rho {p['rho_f']!r} mu {p['mu_f']!r} field turbulent_pipe {p['U']!r} {R!r} 0 0\n"
             f"variable ry atom {0.1 * p['U']!r}*y/sqrt(y*y+z*z)\nvariable rz atom {0.1 * p['U']!r}*z/sqrt(y*y+z*z)\n"
             "velocity all set 0 v_ry v_rz")
    v = dict(boundary="p f f", lo=0, hi=0, d=d, rho_p=p["rho_p"], skin=0.3 * d, E=p["E_p"], e=0.3,
             gamma=p["gamma"], hyst=0.5, dt=dt, every=max(nsteps // 20, 1), nsteps=nsteps, extra_thermo="v_vmax")
    text = text.replace("${atoms}", atoms).replace("${velocity}", "").replace("${fixes}", fixes)
    res, msg, out = outcome(work, text, v)
    if res == "stops":
        return res, msg, ""
    r = np.array(lammps.thermo_rows(out))
    return res, msg, ("finite" if np.all(np.isfinite(r)) else "NaN") + f", {nsteps} steps of {dt:.2g} s"


def coupled_scene(work, St_e, phi):
    sys.path.insert(0, str(REPO / "tests" / "lammps"))
    import test_coupling as tc
    # the stand-in's box and spheres (tests/lammps/test_coupling.py), at the groups' St_e and
    # loading rho_p phi/rho_f, dt = tau_p/h with the case's h = 1/(80 000 St_e), an exchange every 500 steps
    chi = 18 * St_e / (5e-3**2 * 1e4)
    loading = chi * phi / (1 - phi)
    n = 16
    L = tc.two_way_box(n, loading)
    h = 1 / (80000 * St_e)
    dt = h * tc.TAU
    nsteps = 5000
    log = pathlib.Path(work) / "fluid.log"
    try:
        out, _ = tc.coupled(pathlib.Path(work), tc.slab_positions(n, L), L, peerargs=f"--log {log}", every=500,
                            dt=dt, nsteps=nsteps, set_v="velocity all set 0.1 0 0", extra="",
                            terms="drag_integration exponential" if h > 0.5 else "")
    except RuntimeError as exc:
        msg = re.search(r"ERROR[^:]*: (.*)", str(exc))
        return "stops", msg.group(1) if msg else str(exc)[-200:], ""
    fluid = np.loadtxt(log)
    rows = dict(tc.thermo_rows(out))
    m = theory.sphere_mass(tc.D, tc.RHO_P)
    Vf = L**3 - n * math.pi / 6 * tc.D**3
    P0 = n * m * 0.1
    err = max(abs(rows[int(s)] + tc.RHO_F * Vf * u - P0) / P0 for s, u in zip(fluid[:, 0], fluid[:, 1]) if int(s) in rows)
    return "runs", "", f"loading {loading:.3g}, momentum error {err:.1e}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--out", default=str(REPO / "bench" / "tables" / "stability_map.md"))
    a = ap.parse_args(argv)
    lines = ["| scene | corner | outcome | message (first warning or the error) | invariant |", "|---|---|---|---|---|"]

    def add(scene, corner, res, msg, inv):
        lines.append(f"| {scene} | {corner} | {res} | {msg[:160]} | {inv} |")
        print(lines[-1], flush=True)

    with tempfile.TemporaryDirectory() as tmp:
        k = 0

        def work():
            nonlocal k
            k += 1
            return pathlib.Path(tmp) / f"s{k}"
        for lam in (5e2, 5e3, 5e4, 5e5):
            for Ad in (0.0, 0.05, 0.64):
                for resolved in (False, True):
                    res, msg, inv, dt = contact_scene(work(), lam, Ad, resolved)
                    add("contacts", f"lambda {lam:g}, Ad {Ad:g}, dt {dt:.2g} s{' (t_c/50)' if resolved else ''}",
                        res, msg, inv)
        for St_e in (1e-6, 1e-5, 0.01, 1.0, 100.0):
            for scheme in ("explicit", "exponential"):
                res, msg, inv = drag_scene(work(), St_e, scheme)
                add("drag", f"St_e {St_e:g}, {scheme}", res, msg, inv)
        res, msg, inv = dense_scene(work())
        add("dense", "phi 0.1, alpha_f 0.9, Ad 0.64, shear", res, msg, inv)
        for lam in (5e2, 5e5):
            for Ad in (0.05, 0.64):
                res, msg, inv = wall_scene(work(), lam, Ad)
                add("wall", f"lambda {lam:g}, Ad {Ad:g}", res, msg, inv)
        if os.access(os.environ["JKRFLOW_MIXED_FLUID"], os.X_OK):
            for St_e in (0.01, 100.0):
                for phi in (1e-4, 0.1):
                    res, msg, inv = coupled_scene(work(), St_e, phi)
                    add("coupled", f"St_e {St_e:g}, phi {phi:g}", res, msg, inv)
    out = pathlib.Path(a.out)
    out.write_text("# Stability map\n\nMade by `PYTHONPATH=python /usr/bin/python3 bench/stability_map.py` "
                   "(its docstring: the scenes).\n\n" + "\n".join(lines) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
