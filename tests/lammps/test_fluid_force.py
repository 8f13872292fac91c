"""LAMMPS-level tests of fix fluid/force on single particles in prescribed flows, against the
analytic solutions (Stokes drag and settling, buoyancy, Dennis et al. torque)."""
import math
import pathlib

import pytest

from jkrflow import lammps, theory

ONE = lammps.preamble("-1 1 -1 1 -1 1", ghost_velocity=False) + """
create_atoms 1 single 0.0 ${y0} 0.0
set         type 1 diameter ${d}
set         type 1 density ${rho_p}
set         atom 1 vx ${vx}
set         atom 1 omega ${wx} 0.0 0.0
timestep    ${dt}
fix         integrate all nve/sphere
${extra}
fix         ff all fluid/force rho ${rho_f} mu ${mu} ${terms} field ${field}
compute     w all property/atom omegax
variable    wxa atom c_w
variable    wx1 equal v_wxa[1]
variable    vx1 equal vx[1]
variable    vy1 equal vy[1]
variable    vz1 equal vz[1]
thermo_style custom step time v_vx1 v_vy1 v_vz1 v_wx1 f_ff[1] f_ff[2] f_ff[3]
thermo_modify format float %.15g
thermo      ${every}
run         ${nsteps}
"""


def run(tmp_path, **kw):
    p = dict(y0=0.0, d=1e-5, rho_p=2500.0, vx=0.0, wx=0.0, rho_f=1.2, mu=1.8e-5, extra="",
             terms="drag stokes lift_shear no lift_rotation no torque no", every=100)
    p.update(kw)
    text = ONE.replace("${extra}", p.pop("extra"))   # commands, put in the input itself
    out = lammps.run(text, tmp_path, p)
    rows = []
    on = False
    for line in out.splitlines():
        w = line.split()
        if w[:2] == ["Step", "Time"]:
            on = True
            continue
        if on:
            try:
                rows.append([float(x) for x in w])
            except ValueError:
                on = False
    return out, rows


def test_release_in_a_uniform_stream_follows_stokes_relaxation(tmp_path):
    # v(t) = U (1 - exp(-t/tau_p)), tau_p = rho_p d^2/(18 mu): within 0.5 % at every output over
    # 3 tau_p (dt = tau_p/1000).
    tau = theory.response_time(1e-5, 2500.0, 1.8e-5)
    _, rows = run(tmp_path, dt=tau / 1000, nsteps=3000, field="uniform 1.0 0.0 0.0")
    assert len(rows) == 31
    for r in rows[1:]:
        t, vx = r[1], r[2]
        assert vx == pytest.approx(1.0 - math.exp(-t / tau), rel=0.005, abs=0), t


def test_a_fix_can_supply_the_fluid_sample(tmp_path):
    # The same stream given through another fix's per-atom array (u_f, omega_f, alpha_f): the
    # interface the coupler uses. Same relaxation within 0.5 %.
    tau = theory.response_time(1e-5, 2500.0, 1.8e-5)
    extra = "\n".join(["variable one atom 1.0", "variable zero atom 0.0",
                       "fix src all store/state 0 v_one v_zero v_zero v_zero v_zero v_zero v_one"])
    _, rows = run(tmp_path, dt=tau / 1000, nsteps=2000, field="fix src", extra=extra)
    t, vx = rows[-1][1], rows[-1][2]
    assert vx == pytest.approx(1.0 - math.exp(-t / tau), rel=0.005, abs=0)


@pytest.mark.parametrize("law,alpha", [("stokes", 1.0), ("bso", 0.9)])
def test_settling_reaches_the_terminal_velocity(tmp_path, law, alpha):
    # A 100 um glass sphere settling in water under gravity with buoyancy: Stokes terminal velocity
    # (rho_p - rho_f) g d^2/(18 mu) within 0.5 %; with BSO at alpha_f = 0.9 the self-consistent
    # 3 pi mu d alpha^2 F(Re) v = (rho_p - rho_f) g V (theory.terminal_velocity_bso), within 0.5 %.
    d, rho_p, rho_f, mu, g = 1e-4, 2500.0, 1000.0, 1e-3, 9.81
    tau = theory.response_time(d, rho_p, mu)
    extra = "fix grav all gravity 9.81 vector 0 0 -1"
    terms = f"drag {law} lift_shear no lift_rotation no torque no alpha {alpha} buoyancy 0 0 -9.81"
    _, rows = run(tmp_path, d=d, rho_f=rho_f, mu=mu, dt=tau / 2000, nsteps=20000, every=1000,
                  extra=extra, terms=terms, field="uniform 0 0 0")
    vz = -rows[-1][4]
    expected = ((rho_p - rho_f) * g * d * d / (18 * mu) if law == "stokes"
                else theory.terminal_velocity_bso(d, rho_p, rho_f, mu, g, alpha))
    assert vz == pytest.approx(expected, rel=0.005, abs=0)
    if law == "bso":
        assert expected < 0.5 * (rho_p - rho_f) * g * d * d / (18 * mu)   # the dense drag is much larger


def test_spin_decays_in_still_fluid(tmp_path):
    # omega(t) = omega0 exp(-t/tau_r), tau_r = rho_p d^2/(60 mu) (Stokes torque; Re_r = 7e-3 << 32):
    # within 1 % at t = tau_r and 2 tau_r.
    tau_r = theory.spin_response_time(1e-5, 2500.0, 1.8e-5)
    _, rows = run(tmp_path, wx=1000.0, dt=tau_r / 1000, nsteps=2000, every=1000,
                  terms="drag stokes lift_shear no lift_rotation no torque yes", field="uniform 0 0 0")
    for r in rows[1:]:
        assert r[5] == pytest.approx(1000.0 * math.exp(-r[1] / tau_r), rel=0.01, abs=0)


def test_lagging_particle_in_shear_drifts_to_the_faster_fluid_with_saffman_lift(tmp_path):
    # u_x = G y with G = 1000/s, a particle at y = 0 moving at -1 mm/s (slip +1 mm/s, Re_p = 7e-4,
    # eps = sqrt(nu G)/|w| = 122: J* = 1 to 2e-5): the shear lift is Saffman's
    # 1.615 mu d |w| sqrt(G d^2/nu) toward +y (within 1 %: the slip changes during the first step),
    # and the particle drifts to +y.
    d, mu, rho_f, G = 1e-5, 1.8e-5, 1.2, 1000.0
    nu = mu / rho_f
    tau = theory.response_time(d, 2500.0, mu)
    _, rows = run(tmp_path, vx=-1e-3, dt=tau / 1000, nsteps=100, every=1, field=f"shear {G} 0.0",
                  terms="drag stokes lift_shear yes lift_rotation no torque no")
    saffman = 1.615 * mu * d * 1e-3 * math.sqrt(G * d * d / nu)
    assert rows[0][7] == pytest.approx(saffman, rel=0.01, abs=0)
    assert rows[-1][3] > 0.0   # vy: toward the faster fluid


def test_too_large_time_step_is_an_error_and_a_coarse_one_a_warning(tmp_path):
    tau = theory.response_time(1e-5, 2500.0, 1.8e-5)
    with pytest.raises(RuntimeError, match="at least twice the shortest particle response time"):
        run(tmp_path / "big", dt=3 * tau, nsteps=10, field="uniform 1 0 0")
    out, _ = run(tmp_path / "coarse", dt=0.5 * tau, nsteps=10, field="uniform 1 0 0")
    assert "WARNING: fix fluid/force: time step" in out


def test_bad_input_is_named(tmp_path):
    with pytest.raises(RuntimeError, match="dynamic viscosity mu = -1 must be > 0"):
        run(tmp_path / "mu", mu=-1.0, dt=1e-6, nsteps=1, field="uniform 1 0 0")
    with pytest.raises(RuntimeError, match="unknown drag law wen_yu"):
        run(tmp_path / "law", terms="drag wen_yu", dt=1e-6, nsteps=1, field="uniform 1 0 0")


@pytest.mark.parametrize("law,alpha", [("bso", "1.5"), ("bso", "2"), ("bso", "0"), ("stokes", "1.5")])
def test_bad_fluid_fraction_from_a_source_is_named(tmp_path, law, alpha):
    # alpha_f outside (0, 1] from the sample fix: BSO tests it when its coefficients change (alpha 2,
    # phi = -1, must not pass for coefficients already there), the other laws every step; either
    # way the error names the value, the atom and the fix.
    extra = "\n".join(["variable one atom 1.0", "variable zero atom 0.0", f"variable al atom {alpha}",
                       "fix src all store/state 0 v_one v_zero v_zero v_zero v_zero v_zero v_al"])
    with pytest.raises(RuntimeError, match=rf"fluid volume fraction {alpha} at atom 1 from fix src is outside \(0, 1\]"):
        run(tmp_path, dt=1e-6, nsteps=2, field="fix src", extra=extra, terms=f"drag {law}")


@pytest.mark.parametrize("terms", ["drag bso lift_shear no lift_rotation no torque no",
                                   "drag stokes lift_shear yes lift_rotation yes torque yes"])
def test_non_finite_force_names_its_atom(tmp_path, terms):
    # An infinite fluid velocity at atom 2 of 2 from a source fix: the sums of the step are tested
    # once, and the error then names that atom and its slip.
    extra = "\n".join(["create_atoms 1 single 0.5 0.0 0.0", "set atom 2 diameter 1e-5 density 2500",
                       "variable big atom (id==2)*1e308*1e308", "variable zero atom 0.0", "variable one atom 1.0",
                       "fix src all store/state 0 v_big v_zero v_zero v_zero v_zero v_one v_one"])
    with pytest.raises(RuntimeError, match=r"non-finite fluid force or torque on atom 2 at step 0 \(slip inf 0 0\)"):
        run(tmp_path, dt=1e-6, nsteps=2, field="fix src", extra=extra, terms=terms)


def test_works_together_with_jkr_rolling(tmp_path):
    # Two adhesive spheres in a uniform stream, one thrown at the other at 5 cm/s (below their
    # sticking velocity of ~7 cm/s for E* ~ 5e7 Pa): the drag acts on both while the contact
    # forms and holds (negative stored energy at the end).
    text = ONE.replace("${extra}", "").replace("region      box block -1 1 -1 1 -1 1",
                                               "region      box block -5e-5 5e-5 -5e-5 5e-5 -5e-5 5e-5")
    text = text.replace("create_atoms 1 single 0.0 ${y0} 0.0",
                        "create_atoms 1 single 0.0 0.0 0.0\ncreate_atoms 1 single -1.002e-5 0.0 0.0")
    text = text.replace("fix         integrate all nve/sphere",
                        "comm_modify vel yes\nneighbor 1e-6 bin\npair_style jkr/rolling\n"
                        "pair_coeff * * E 1e8 nu 0.3 e 0.5 mu 0.3 gamma 0.01 hysteresis 0.5\n"
                        "fix         integrate all nve/sphere")
    text = text.replace("set         atom 1 vx ${vx}", "set         atom 2 vx 0.05")
    text = text.replace("thermo_style custom step time v_vx1 v_vy1 v_vz1 v_wx1 f_ff[1] f_ff[2] f_ff[3]",
                        "variable vx2 equal vx[2]\nthermo_style custom step time v_vx1 v_vx2 pe f_ff[1]")
    p = dict(y0=0.0, d=1e-5, rho_p=2500.0, vx=0.0, wx=0.0, rho_f=1.2, mu=1.8e-5,
             terms="drag bso", field="uniform 0.01 0 0", dt=1e-9, nsteps=20000, every=20000)
    out = lammps.run(text, tmp_path, p)
    last = [float(x) for x in out.split("Loop time")[0].strip().splitlines()[-1].split()]
    assert last[5] != 0.0        # the fluid acts on the pair
    assert last[4] < 0.0         # held in an adhesive contact: negative stored energy


def test_interval_average_is_the_momentum_handed_over(tmp_path):
    # The per-atom average (columns 4-6) is the fluid impulse of the run's N steps over N dt: with
    # velocity Verlet, m (v_N - v_0) = dt (F_0/2 + F_1 + ... + F_{N-1} + F_N/2) = N dt F_avg
    # (1e-9 relative: round-off). What fix cfd/couple hands to the fluid is exactly what the
    # particles received.
    tau = theory.response_time(1e-5, 2500.0, 1.8e-5)
    extra = "variable favg equal F_ff[1][4]\nvariable finst equal F_ff[1][1]"
    text = ONE.replace("${extra}", extra).replace("thermo_style custom step time v_vx1",
                                                  "thermo_style custom step time v_favg v_finst v_vx1")
    dt, n = tau / 1000, 1000
    p = dict(y0=0.0, d=1e-5, rho_p=2500.0, vx=0.0, wx=0.0, rho_f=1.2, mu=1.8e-5,
             terms="drag stokes lift_shear no lift_rotation no torque no", field="uniform 1.0 0 0",
             dt=dt, nsteps=n, every=n)
    out = lammps.run(text, tmp_path, p)
    rows = [l.split() for l in out.split("Loop time")[0].splitlines() if l.split()[:1] in (["0"], [str(n)])]
    F0, (favg, FN, vN) = float(rows[0][3]), [float(x) for x in rows[-1][2:5]]
    m = theory.sphere_mass(1e-5, 2500.0)
    assert F0 != FN
    assert n * dt * favg == pytest.approx(m * vN, rel=1e-9, abs=0)


def test_high_particle_reynolds_number_is_warned_about_once(tmp_path):
    # A 10 um sphere moving at 100 m/s through air: Re_p = 67 > 50, the lift fits' bound.
    tau = theory.response_time(1e-5, 2500.0, 1.8e-5)
    out, _ = run(tmp_path, vx=-100.0, dt=tau / 1000, nsteps=20, every=10, field="shear 1000 0",
                 terms="drag bso")
    assert out.count("WARNING: fix fluid/force: particle Reynolds number") == 1


def test_fix_modify_reset_average_starts_a_new_interval(tmp_path):
    # Two runs with a reset between them: the average then covers only the second run's N steps,
    # and N dt F_avg is that run's momentum gain (1e-9).
    tau = theory.response_time(1e-5, 2500.0, 1.8e-5)
    dt, n = tau / 1000, 500
    extra = "variable favg equal F_ff[1][4]\nvariable finst equal F_ff[1][1]"
    text = ONE.replace("${extra}", extra).replace("thermo_style custom step time v_vx1",
                                                  "thermo_style custom step time v_favg v_finst v_vx1")
    text += "fix_modify  ff reset_average\nrun         ${nsteps}\n"
    p = dict(y0=0.0, d=1e-5, rho_p=2500.0, vx=0.0, wx=0.0, rho_f=1.2, mu=1.8e-5,
             terms="drag stokes lift_shear no lift_rotation no torque no", field="uniform 1.0 0 0",
             dt=dt, nsteps=n, every=n)
    out = lammps.run(text, tmp_path, p)
    second = out.split("Loop time")[1]
    rows = [l.split() for l in second.splitlines() if l.split()[:1] in ([str(n)], [str(2 * n)])]
    (F0, v0), (favg, FN, vN) = (float(rows[0][3]), float(rows[0][4])), [float(x) for x in rows[-1][2:5]]
    m = theory.sphere_mass(1e-5, 2500.0)
    assert n * dt * favg == pytest.approx(m * (vN - v0), rel=1e-9, abs=0)


def test_source_fix_with_bso_matches_the_prescribed_field(tmp_path):
    # BSO through a source fix (per-atom coefficients, cached per alpha_f) against the same
    # stream prescribed (coefficients computed once): the same trajectory to round-off (1e-12).
    tau = theory.response_time(1e-5, 2500.0, 1.8e-5)
    extra = "\n".join(["variable one atom 1.0", "variable zero atom 0.0", "variable al atom 0.9",
                       "fix src all store/state 0 v_one v_zero v_zero v_zero v_zero v_zero v_al"])
    terms = "drag bso lift_shear no lift_rotation no torque no"
    _, src = run(tmp_path / "src", dt=tau / 1000, nsteps=500, field="fix src", extra=extra, terms=terms)
    _, pre = run(tmp_path / "pre", dt=tau / 1000, nsteps=500, field="uniform 1 0 0", terms=terms + " alpha 0.9")
    assert src[-1][2] == pytest.approx(pre[-1][2], rel=1e-12, abs=0)
    assert src[-1][2] > 1.0 - math.exp(-0.5)   # t = tau/2: BSO at alpha 0.9 relaxes faster than Stokes


def _lagging_in_shear(tmp_path, tol, vx=-0.12, terms="lift_shear yes lift_rotation yes torque yes"):
    # u_x = G y, G = 1000/s; a particle at y = 0 lagging by |vx| relaxes by Stokes drag over one
    # tau_p (|w| falls by e), so the lift coefficients change and must be recomputed as it goes.
    # dt = tau_p/10^4 (the main job's is tau_p/80 000).
    tau = theory.response_time(1e-5, 2500.0, 1.8e-5)
    # The lift alone: the fluid force's y minus the drag's, k (u_y - v_y) with u_y = 0 (column 7).
    text = ONE.replace("${extra}", "variable lift equal F_ff[1][2]+F_ff[1][10]*vy[1]").replace(
        "thermo_style custom step time v_vx1 v_vy1 v_vz1 v_wx1 f_ff[1] f_ff[2] f_ff[3]",
        "thermo_style custom step time v_vx1 v_vy1 v_vz1 v_wx1 f_ff[1] v_lift f_ff[3] f_ff[4]")
    p = dict(y0=0.0, d=1e-5, rho_p=2500.0, vx=vx, wx=100.0, rho_f=1.2, mu=1.8e-5, dt=tau / 10000,
             nsteps=10000, every=500, field="shear 1000 0.0", terms=f"drag stokes {terms} coeff_tol {tol}")
    out = lammps.run(text, tmp_path, p)
    rows = [[float(x) for x in l.split()] for l in out.split("Loop time")[0].splitlines()
            if len(l.split()) == 10 and l.split()[0].isdigit()]
    return rows


@pytest.mark.parametrize("terms,rel", [("lift_shear yes lift_rotation no torque no", 5e-3),
                                       ("lift_shear no lift_rotation yes torque yes", 1e-4)])
def test_kept_lift_coefficients_stay_within_their_tolerance_of_the_fits(tmp_path, terms, rel):
    # Slip 0.12 m/s: eps = sqrt(nu G)/|w| = 1 -> 2.7 (J*'s middle branch, Re_p = 0.08). coeff_tol t
    # keeps a coefficient while the squares it depends on stay within t (the magnitudes within
    # t/2). The shear coefficient's log-slope in |w| here is J*'s, 2.17 (1 - a/2) <= 0.6 at eps >= 1,
    # the rotational one's below 0.02 (g = 1 - O(Re_p^1/2)): each lift (the y force less the drag's;
    # one term at a time, as their sum can cancel) at every output within t/2 (shear) and t/100
    # (rotation) of the every-step fits, t = 1e-2 (measured 2.2e-3 and 2e-5; t = 0.1 gives 2.8e-2
    # and 2.4e-4: the bounds tell them apart); the coefficients are recomputed on a small share of
    # the steps (f_ff[4]), at 0 on all.
    exact, kept = _lagging_in_shear(tmp_path / "exact", 0.0, terms=terms), _lagging_in_shear(tmp_path / "kept", 1e-2, terms=terms)
    assert len(exact) == len(kept) == 21
    for e, k in zip(exact[1:], kept[1:]):
        assert k[7] == pytest.approx(e[7], rel=rel, abs=0)
    assert abs(exact[0][7] / exact[-1][7]) > 1.5          # the lift changed over the run
    assert exact[-1][9] == 1.0
    # |w|^2 changes by 0.02 % a step, |Omega|^2 by up to 2 dt/tau_r = 0.07 % (the spin-up)
    assert 0.0 < kept[-1][9] < 0.2


def test_kept_shear_lift_across_the_low_branch_of_j_star(tmp_path):
    # Slip 2.4 m/s relaxing to 0.9 m/s: eps = 0.05 -> 0.14, across 0.1 where the J* fit jumps by a
    # factor of 3 (a coefficient kept across it would be 3x off). There the relative slope of J* is
    # ~5, but J* itself is ~1e-3: the kept shear lift is within t/2 of Saffman's scale (J* = 1,
    # 1.615 mu d |w| sqrt(G d^2/nu)) of the fits' at every output, t = 1e-2.
    terms = "lift_shear yes lift_rotation no torque no"
    exact = _lagging_in_shear(tmp_path / "exact", 0.0, vx=-2.4, terms=terms)
    kept = _lagging_in_shear(tmp_path / "kept", 1e-2, vx=-2.4, terms=terms)
    d, mu, nu, G = 1e-5, 1.8e-5, 1.5e-5, 1000.0
    eps = [math.sqrt(nu * G) / math.hypot(e[2], e[3]) for e in exact]
    assert eps[0] < 0.1 < eps[-1]
    for e, k in zip(exact[1:], kept[1:]):
        saffman = 1.615 * mu * d * math.hypot(e[2], e[3]) * math.sqrt(G * d * d / nu)
        assert abs(k[7] - e[7]) <= 0.5e-2 * saffman
    assert kept[-1][9] < 0.2


def test_restart_with_other_lift_settings_recomputes_the_coefficients(tmp_path):
    # The kept coefficients go into the restart file; a run that reads it with other lift terms (or
    # rho, mu) must not use them: its lift equals that of the fits computed afresh (coeff_tol 0).
    tau = theory.response_time(1e-5, 2500.0, 1.8e-5)
    head = ONE.split("${extra}")[0].replace("${dt}", repr(tau / 10000))
    first = (head + "fix ff all fluid/force rho 1.2 mu 1.8e-5 drag stokes lift_shear no field shear 1000 0.0\n"
             "run 200\nwrite_restart ${dir}/state.restart\n")
    text = first.replace("${y0}", "0.0").replace("${d}", "1e-5").replace("${rho_p}", "2500.0").replace(
        "${vx}", "-0.12").replace("${wx}", "100.0")
    after = ("plugin load ${plugin}\nread_restart ${dir}/state.restart\ntimestep " + repr(tau / 10000) + "\n"
             "fix integrate all nve/sphere\n"
             "fix ff all fluid/force rho 1.2 mu 1.8e-5 drag stokes lift_shear yes coeff_tol ${tol} field shear 1000 0.0\n"
             "thermo_style custom step f_ff[2] f_ff[4]\nthermo_modify format float %.15g\nthermo 10\nrun 10\n")
    outs = {}
    for tol in ("0", "1e-2"):
        d = tmp_path / tol
        d.mkdir()
        lammps.run(text, d, {"dir": str(d)})
        outs[tol] = lammps.run(after, d, {"dir": str(d), "tol": tol})
    rows = {t: [l.split() for l in o.split("Loop time")[0].splitlines() if l.split()[:1] == ["210"]] for t, o in outs.items()}
    assert "differ from the restart file's" in outs["1e-2"]
    assert float(rows["1e-2"][-1][1]) == pytest.approx(float(rows["0"][-1][1]), rel=5e-3, abs=0)   # kept since step 201
    assert float(rows["0"][-1][1]) != 0.0


OLD_RESTARTS = pathlib.Path(__file__).resolve().parent / "data"


def test_restart_files_of_the_earlier_layouts_are_read(tmp_path):
    # Restart files written by the plugin of the two earlier per-atom layouts (data/, made by
    # data/make_old_restarts.sh: one sphere in a shear flow, 200 steps with the exact shear lift):
    # layout 1 holds no kept coefficients, layout 2 holds them without their window's bounds, so
    # either way they are recomputed at the first step (layout 2 says so). The 10 steps after each
    # give what the same steps give from this version's own file (written at coeff_tol 0, read at
    # 1e-2: recomputed too): vx within 1e-9 relative, vy and the force's y component within 1e-4.
    # The files' 200 steps ran with the earlier J* fit constant (0.38485 for e^(-0.955): J* 3e-5 low
    # at eps = 1, the scene's), so vy, which only the lift makes, differs by 2.7e-5.
    tau = theory.response_time(1e-5, 2500.0, 1.8e-5)
    head = ONE.split("${extra}")[0].replace("${dt}", repr(tau / 10000))
    first = (head + "fix ff all fluid/force rho 1.2 mu 1.8e-5 drag stokes lift_shear yes coeff_tol 0 "
             "field shear 1000 0.0\nrun 200\nwrite_restart ${dir}/state.restart\n")
    first = first.replace("${y0}", "0.0").replace("${d}", "1e-5").replace("${rho_p}", "2500.0").replace(
        "${vx}", "-0.12").replace("${wx}", "100.0")
    after = ("plugin load ${plugin}\nread_restart ${file}\ntimestep " + repr(tau / 10000) + "\n"
             "fix integrate all nve/sphere\n"
             "fix ff all fluid/force rho 1.2 mu 1.8e-5 drag stokes lift_shear yes coeff_tol 1e-2 field shear 1000 0.0\n"
             "variable vx1 equal vx[1]\nvariable vy1 equal vy[1]\n"
             "thermo_style custom step v_vx1 v_vy1 f_ff[2]\nthermo_modify format float %.17g\nthermo 10\nrun 10\n")
    (tmp_path / "now").mkdir()
    lammps.run(first, tmp_path / "now", {"dir": str(tmp_path / "now")})
    files = {"now": tmp_path / "now" / "state.restart", "layout1": OLD_RESTARTS / "fluid_force_layout1.restart",
             "layout2": OLD_RESTARTS / "fluid_force_layout2.restart"}
    outs, rows = {}, {}
    for name, f in files.items():
        d = tmp_path / ("read_" + name)
        d.mkdir()
        outs[name] = lammps.run(after, d, {"file": str(f)})
        rows[name] = [[float(x) for x in l.split()[1:]] for l in outs[name].split("Loop time")[0].splitlines()
                      if l.split()[:1] == ["210"]][-1]
    assert "the restart file keeps them in an older layout" in outs["layout2"]
    assert "older layout" not in outs["layout1"] and "differ from the restart file's" in outs["now"]
    for name in ("layout1", "layout2"):
        assert rows[name][0] == pytest.approx(rows["now"][0], rel=1e-9, abs=0), name
        assert rows[name][1:] == pytest.approx(rows["now"][1:], rel=1e-4, abs=0), name
    assert rows["now"][2] != 0.0 and rows["now"][1] != 0.0   # a lift, and the slip it turned


def test_coeff_tol_out_of_range_is_named(tmp_path):
    with pytest.raises(RuntimeError, match="coeff_tol = 0.5 must be in"):
        run(tmp_path, terms="drag bso coeff_tol 0.5", dt=1e-6, nsteps=1, field="uniform 1 0 0")


# --- drag_integration exponential (models/drag_integration.h)

EXP = "drag stokes lift_shear no lift_rotation no torque no drag_integration exponential"


def _first_step_error(h):
    # Exponential: the half-step velocities (those that move the particle) relax exactly, and the
    # printed full-step velocity is the mean of two of them: its error is largest at the first step,
    # e^{-h/2} (1 - e^{-h/2})^2 / 2 of the initial slip (<= h^2/8).
    return math.exp(-h / 2) * (1.0 - math.exp(-h / 2)) ** 2 / 2


@pytest.mark.parametrize("h", [0.01, 10.0])
@pytest.mark.parametrize("what", ["slip", "spin"])
def test_exponential_drag_relaxes_at_any_time_step(tmp_path, h, what):
    # Released at rest in a uniform stream, v = U (1 - e^{-t/tau_p}); or spinning in still fluid,
    # omega = omega_0 e^{-t/tau_r}; dt = h tau. At h = 10 within 0.5 % at every step (the explicit
    # scheme is refused there); at every h the largest error is _first_step_error(h) to 1e-6.
    if what == "slip":
        tau = theory.response_time(1e-5, 2500.0, 1.8e-5)
        kw = dict(field="uniform 1.0 0.0 0.0", terms=EXP)
        col, exact = 2, lambda t: 1.0 - math.exp(-t / tau)
    else:
        tau = theory.spin_response_time(1e-5, 2500.0, 1.8e-5)
        kw = dict(field="uniform 0 0 0", wx=1.0, terms=EXP.replace("torque no", "torque yes"))
        col, exact = 5, lambda t: math.exp(-t / tau)
    n = max(5, math.ceil(5 / h))
    out, rows = run(tmp_path, dt=h * tau, nsteps=n, every=1, **kw)
    assert "drag integrated exponentially" in out
    assert len(rows) == n + 1
    errors = [abs(r[col] - exact(r[1])) for r in rows[1:]]
    assert max(errors) == pytest.approx(_first_step_error(h), rel=1e-6, abs=1e-12)
    if h >= 10:
        assert max(errors) < 0.005
        with pytest.raises(RuntimeError, match="explicit drag is unstable; use drag_integration exponential"):
            run(tmp_path / "explicit", dt=h * tau, nsteps=n, every=1, **dict(kw, terms=kw["terms"].replace(
                "exponential", "explicit")))


def test_exponential_drag_settles_at_the_terminal_velocity_and_hands_the_fluid_its_impulse(tmp_path):
    # Settling under gravity at dt = 10 tau_p: the Stokes terminal velocity g tau_p to 1e-9 (the
    # scheme's fixed point is exact); the interval average is the fluid's impulse, N dt F_avg =
    # m v_N + N dt m g (gravity's share is the rest), to 1e-9.
    d, rho_p, mu = 1e-5, 2500.0, 1.8e-5
    tau = theory.response_time(d, rho_p, mu)
    n = 40
    extra = "fix grav all gravity 9.81 vector 0 0 -1"
    text_terms = EXP
    out, rows = run(tmp_path, dt=10 * tau, nsteps=n, every=n, extra=extra, terms=text_terms, field="uniform 0 0 0")
    assert -rows[-1][4] == pytest.approx(9.81 * tau, rel=1e-9, abs=0)
    text = ONE.replace("${extra}", extra + "\nvariable favg equal F_ff[1][6]").replace(
        "thermo_style custom step time v_vx1", "thermo_style custom step time v_favg v_vx1")
    p = dict(y0=0.0, d=d, rho_p=rho_p, vx=0.0, wx=0.0, rho_f=1.2, mu=mu, terms=EXP, field="uniform 0 0 0",
             dt=10 * tau, nsteps=n, every=n)
    last = lammps.run(text, tmp_path / "impulse", p).split("Loop time")[0].strip().splitlines()[-1].split()
    favg, vz = float(last[2]), float(last[5])
    m = theory.sphere_mass(d, rho_p)
    assert n * 10 * tau * favg == pytest.approx(m * vz + n * 10 * tau * m * 9.81, rel=1e-9, abs=0)


def test_exponential_drag_warns_about_forces_added_after_it(tmp_path):
    # fix gravity defined after fix fluid/force adds its force after the relaxation: a warning names
    # it, and the particle settles at 1/phi(10) ~ 10 times the terminal velocity (why it matters).
    tau = theory.response_time(1e-5, 2500.0, 1.8e-5)
    text = ONE.replace("${extra}", "").replace("thermo_style", "fix grav all gravity 9.81 vector 0 0 -1\nthermo_style")
    p = dict(y0=0.0, d=1e-5, rho_p=2500.0, vx=0.0, wx=0.0, rho_f=1.2, mu=1.8e-5, terms=EXP, field="uniform 0 0 0",
             dt=10 * tau, nsteps=40, every=40)
    out = lammps.run(text, tmp_path, p)
    assert "WARNING: fix fluid/force: fix grav (gravity) is defined after fix ff" in out
    vz = -float(out.split("Loop time")[0].strip().splitlines()[-1].split()[4])
    assert vz > 5 * 9.81 * tau


def test_bad_drag_integration_is_named(tmp_path):
    with pytest.raises(RuntimeError, match="unknown drag_integration implicit"):
        run(tmp_path, terms="drag stokes drag_integration implicit", dt=1e-6, nsteps=1, field="uniform 1 0 0")


def test_responsive_particles_collide_at_the_cases_time_step_with_either_integration(tmp_path):
    # Two St_e = 0.01 spheres of the paper's groups (Re 10 000, eps 5e-3, lambda 500, Ad 0.05,
    # e 0.3: jkrflow.pipe.case.physical) at the case's DEM time step, one thrown at the other at
    # U/10 in still air: dt/tau_p = 1/(80 000 St_e) = 1.25e-3, so the explicit scheme runs too;
    # the exponential one gives the same collision (velocities after it within 1 % of the
    # explicit run's, both schemes first order in h there).
    from jkrflow import pipe
    p = pipe.case.physical(pipe.case.Groups(St_e=0.01, lam=500.0, Ad=0.05))
    assert p["dt_dem"] / p["tau_p"] == pytest.approx(1.25e-3, rel=1e-9)
    d = p["d_p"]
    res = {}
    for scheme in ("explicit", "exponential"):
        text = ONE.replace("${extra}", "").replace("region      box block -1 1 -1 1 -1 1",
                                                   f"region      box block {-5 * d} {5 * d} {-5 * d} {5 * d} {-5 * d} {5 * d}")
        text = text.replace("create_atoms 1 single 0.0 ${y0} 0.0",
                            f"create_atoms 1 single 0.0 0.0 0.0\ncreate_atoms 1 single {-1.01 * d} 0.0 0.0")
        text = text.replace("fix         integrate all nve/sphere",
                            f"comm_modify vel yes\nneighbor {0.3 * d} bin\npair_style jkr/rolling\n"
                            f"pair_coeff * * E {p['E_p']} nu {p['nu_p']} e {p['e']} mu {p['mu_s']} gamma {p['gamma']} hysteresis {p['hysteresis']}\n"
                            "fix         integrate all nve/sphere")
        text = text.replace("set         atom 1 vx ${vx}", f"set         atom 2 vx {0.1 * p['U']}")
        text = text.replace("thermo_style custom step time v_vx1 v_vy1 v_vz1 v_wx1 f_ff[1] f_ff[2] f_ff[3]",
                            "variable vx2 equal vx[2]\nthermo_style custom step time v_vx1 v_vx2 pe")
        kw = dict(y0=0.0, d=d, rho_p=p["rho_p"], vx=0.0, wx=0.0, rho_f=p["rho_f"], mu=p["mu_f"],
                  terms=f"drag bso drag_integration {scheme}", field="uniform 0 0 0", dt=p["dt_dem"],
                  nsteps=2000, every=2000)
        out = lammps.run(text, tmp_path / scheme, kw)
        last = [float(x) for x in out.split("Loop time")[0].strip().splitlines()[-1].split()]
        res[scheme] = last
        assert last[2] > 0.0   # particle 1 was hit
    assert res["exponential"][2] == pytest.approx(res["explicit"][2], rel=0.01)
    assert res["exponential"][3] == pytest.approx(res["explicit"][3], rel=0.01)


def _overdamped_pair(tmp_path, scheme, nsteps, every):
    # Two spheres of the paper's groups at St_e = 5e-6 (Re 10 000, eps 5e-3, lambda 500, Ad 0.05:
    # jkrflow.pipe.case.physical), of diameters d and 1.5 d, pressed together to twice the JKR
    # zero-force overlap, in still air, at the case's DEM step: h = dt/tau_p = 2.5 for the smaller.
    from jkrflow import pipe
    p = pipe.case.physical(pipe.case.Groups(St_e=5e-6, lam=500.0, Ad=0.05))
    d1, d2 = p["d_p"], 1.5 * p["d_p"]
    R = d1 * d2 / (2 * (d1 + d2))
    E = theory.effective_modulus(p["E_p"], p["nu_p"], p["E_p"], p["nu_p"])
    _, a0, _ = theory.jkr_scales(R, E, p["gamma"])
    delta0 = a0**2 / (3 * R)
    gap = (d1 + d2) / 2 - 2 * delta0
    text = ONE.replace("${extra}", "").replace("region      box block -1 1 -1 1 -1 1",
                                               f"region      box block {-5 * d2} {5 * d2} {-5 * d2} {5 * d2} {-5 * d2} {5 * d2}")
    text = text.replace("create_atoms 1 single 0.0 ${y0} 0.0",
                        f"create_atoms 1 single 0.0 0.0 0.0\ncreate_atoms 1 single {gap!r} 0.0 0.0")
    text = text.replace("set         type 1 diameter ${d}", f"set         atom 1 diameter {d1!r}\nset         atom 2 diameter {d2!r}")
    text = text.replace("fix         integrate all nve/sphere",
                        f"comm_modify vel yes\nneighbor {0.3 * d1} bin\npair_style jkr/rolling\n"
                        f"pair_coeff * * E {p['E_p']} nu {p['nu_p']} e {p['e']} mu {p['mu_s']} gamma {p['gamma']} hysteresis 0\n"
                        "fix         integrate all nve/sphere")
    text = text.replace("thermo_style custom step time v_vx1 v_vy1 v_vz1 v_wx1 f_ff[1] f_ff[2] f_ff[3]",
                        "compute rad all property/atom radius\n"
                        "variable rada atom c_rad\n"
                        "variable ov equal (v_rada[1]+v_rada[2]-(x[2]-x[1]))\n"
                        "variable pm equal mass[1]*vx[1]+mass[2]*vx[2]\n"
                        "variable pf equal F_ff[1][4]+F_ff[2][4]\n"
                        "variable p1 equal abs(mass[1]*vx[1])\n"
                        "thermo_style custom step time v_ov v_pm v_pf v_p1")
    kw = dict(y0=0.0, d=d1, rho_p=p["rho_p"], vx=0.0, wx=0.0, rho_f=p["rho_f"], mu=p["mu_f"],
              terms=f"drag stokes lift_shear no lift_rotation no torque no drag_integration {scheme}",
              field="uniform 0 0 0", dt=p["dt_dem"], nsteps=nsteps, every=every)
    out = lammps.run(text, tmp_path, kw)
    rows = []
    for line in out.split("Loop time")[0].splitlines():
        w = line.split()
        if len(w) == 6 and w[0].isdigit():
            rows.append([float(x) for x in w])
    return rows, delta0, p


def test_exponential_drag_relaxes_an_overdamped_adhesive_contact(tmp_path):
    # h = 2.5: the explicit scheme is refused. With the exponential one the pressed pair moves
    # apart without overshoot (inertia is negligible: the overlap falls monotonically) to the JKR
    # zero-force overlap a0^2/(3R) within 1 % (relaxation time k_drag/k_contact ~ 3700 steps,
    # run 20 000); particles' momentum plus the fluid's impulse stay 0 (the contact's share that
    # the two phi hand the fluid differs, 1e-9 of one particle's momentum).
    with pytest.raises(RuntimeError, match="explicit drag is unstable"):
        _overdamped_pair(tmp_path / "explicit", "explicit", 10, 10)
    rows, delta0, p = _overdamped_pair(tmp_path / "exp", "exponential", 20000, 500)
    assert p["dt_dem"] / p["tau_p"] == pytest.approx(2.5, rel=1e-9)
    ov = [r[2] for r in rows]
    assert ov[0] == pytest.approx(2 * delta0, rel=1e-9)
    assert all(b <= a for a, b in zip(ov, ov[1:]))
    assert ov[-1] == pytest.approx(delta0, rel=0.01)
    for r in rows[1:5]:
        n = r[0]
        assert abs(r[3] - n * p["dt_dem"] * r[4]) <= 1e-9 * r[5], n
