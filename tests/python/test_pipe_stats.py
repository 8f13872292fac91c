"""Flow statistics of the pipe (python/jkrflow/pipe/stats.py) on signals and fields whose answers
are known in closed form."""
import math

import numpy as np
import pytest

from jkrflow import pipe


def test_integral_time_scale_of_a_cosine():
    # u = cos(w t): rho(s) = cos(w s), first zero s0 = pi/(2w), tau_L = int_0^s0 cos(w s) ds = 1/w.
    # Sampled at 400 points per period over 200 periods: 1e-3 (the finite record and trapezoid).
    w, dt = 2 * math.pi, 1 / 400
    t = np.arange(200 * 400) * dt
    s, rho = pipe.stats.autocorrelation(np.cos(w * t) + 3.0, dt, max_lag=400)
    tau, s0 = pipe.stats.integral_time_scale(s, rho)
    assert rho[0] == pytest.approx(1.0, rel=1e-12)
    assert s0 == pytest.approx(math.pi / (2 * w), rel=1e-3)
    assert tau == pytest.approx(1 / w, rel=1e-3)


def test_friction_velocity_of_the_blasius_gradient_gives_blasius_re_tau():
    # g = f U^2/(2D) with f = 0.316 Re^-1/4: u_tau = sqrt(g R/2) = U sqrt(f/8), Re_tau = 314 at 10^4.
    U, D, nu = 75.0, 2e-3, 1.5e-5
    f = 0.316 * (U * D / nu) ** -0.25
    u_tau = pipe.stats.friction_velocity(f * U**2 / (2 * D), D / 2)
    assert u_tau * (D / 2) / nu == pytest.approx(pipe.case.blasius_re_tau(1e4), rel=1e-12)
    line = "Pressure gradient source: uncorrected Ubar = 75.00001, pressure gradient = {}\n"
    log = "".join(f"Time = {t}\n" + line.format(g) * 2 for t, g in ((1e-5, 1.0), (2e-5, 2.0), (3e-5, 3.0)))
    assert pipe.stats.pressure_gradients(log).tolist() == [1.0, 1.0, 2.0, 2.0, 3.0, 3.0]
    assert pipe.stats.pressure_gradients(log, 1.5e-5).tolist() == [2.0, 2.0, 3.0, 3.0]


def test_wall_profile_recovers_a_prescribed_law_of_the_wall():
    # Cells whose mean velocity is exactly the law of the wall give it back, bin by bin (the bin
    # average of a smooth profile: 1 % within bins 20 to the centre's width).
    R, nu, u_tau = 1e-3, 1.5e-5, 4.7
    rng = np.random.default_rng(3)
    r = R * np.sqrt(rng.random(200000))
    t = 2 * math.pi * rng.random(len(r))
    x = np.stack([rng.random(len(r)), r * np.cos(t), r * np.sin(t)], axis=1)
    yp = (R - r) * u_tau / nu
    u = np.zeros_like(x)
    u[:, 0] = pipe.stats.law_of_the_wall(yp) * u_tau
    y, U, n = pipe.stats.wall_profile(x, u, R, u_tau, nu, nbins=60)
    assert n.sum() == len(r)
    ok = y > 1
    np.testing.assert_allclose(U[ok], pipe.stats.law_of_the_wall(y[ok]), rtol=0.01)
    assert pipe.stats.law_of_the_wall(5.0) == 5.0
    assert pipe.stats.law_of_the_wall(100.0) == pytest.approx(math.log(100) / 0.41 + 5.2, rel=1e-12)


def test_wall_shear_series_is_read_across_restarts_and_averaged_over_the_window(tmp_path):
    # Two starts of the solver (the second a restart from t = 2e-4 while the first ran to 3e-4,
    # its times computed differently so that they are not bit-identical): the series is the
    # first start's before 2e-4 and the second's from it; tau_w,x = -(u_tau^2 + a sin), so over
    # whole periods u_tau comes back exactly (1e-12) and the batch-mean error of a pure
    # oscillation over whole periods per batch is ~0.
    u_tau, a = 4.7, 3.0
    for start, t in (("0", np.arange(1, 31) * 1e-5 * (1 + 1e-13)), ("0.0002", np.arange(20, 61) * 1e-5)):
        d = tmp_path / start
        d.mkdir()
        lines = ["# Region type : patch wall", "# Time          \tareaAverage(wallShearStress)"]
        for ti in t:
            tau = -(u_tau**2 + a * math.sin(2 * math.pi * ti / 1e-5 / 4)) * (1.0 if start == "0.0002" else 2.0)
            lines.append(f"{ti!r}\t({tau!r} 1e-3 -2e-3)")
        (d / "surfaceFieldValue.dat").write_text("\n".join(lines) + "\n")
    t, tau = pipe.stats.read_wall_shear(tmp_path)
    assert len(t) == 60 and np.all(np.diff(t) > 0)   # 19 of the first start, 41 of the second
    assert tau[18, 0] == pytest.approx(-2 * (u_tau**2 + a * math.sin(2 * math.pi * 19 / 4 * (1 + 1e-13))),
                                       rel=1e-12)                                        # the first start's
    assert tau[19, 0] == pytest.approx(-(u_tau**2 + a * math.sin(2 * math.pi * 20 / 4)), rel=1e-12)  # second's
    u, err, n = pipe.stats.wall_friction_velocity(t, tau, 20.5e-5, 60.5e-5, batches=10)
    assert n == 40
    assert u == pytest.approx(u_tau, rel=1e-12)
    assert err < 1e-12


def test_wall_distance_to_the_faceted_wall_of_the_o_grid():
    # A point d inside the middle of a facet is d from its plane (the plane is R cos(pi/n) from
    # the axis); a wall point (a facet's end, on the circle) is at 0; without n_theta it is R - r.
    R, n = 1e-3, 96
    step = 2 * math.pi / n
    tc = math.pi / 4 + 7.5 * step            # the middle of facet 7
    d = 3e-6
    rm = R * math.cos(math.pi / n) - d
    pts = np.array([[0.0, rm * math.cos(tc), rm * math.sin(tc)],
                    [0.0, R * math.cos(math.pi / 4 + 3 * step), R * math.sin(math.pi / 4 + 3 * step)]])
    y = pipe.stats.wall_distance(pts, R, n)
    assert y[0] == pytest.approx(d, rel=1e-9)
    assert abs(y[1]) < 1e-15
    assert pipe.stats.wall_distance(pts, R)[0] == pytest.approx(R - rm, rel=1e-12)


def _case_with_umean_at(tmp_path, t_start, t_umean):
    """A pipe case folder reduced to what pipe.stats reads before it computes anything."""
    import json
    (tmp_path / "params.json").write_text(json.dumps({"physical": {"D": 2e-3, "U": 75.0, "R": 1e-3, "nu_f": 1.5e-5}}))
    system = tmp_path / "cfd" / "system"
    system.mkdir(parents=True)
    (system / "controlDict").write_text(f"functions {{ fieldAverage {{ type fieldAverage; timeStart {t_start}; }} }}\n")
    folder = tmp_path / "cfd" / repr(t_umean)
    folder.mkdir()
    (folder / "UMean").write_text("internalField uniform (1 0 0);\n")
    return tmp_path


@pytest.mark.parametrize("t_start,folder", [(4e-3, 4e-3), (0.00021333333333333333, 0.0002133333333),
                                            (0.00021666666666666666, 0.0002166666667)])
def test_an_empty_averaging_window_is_named_with_what_to_run(tmp_path, t_start, folder):
    # UMean written at the very time the average starts (the spin-up's end, no coupled run yet):
    # no Re_tau = nan, but the reason and the two ways to get a window. OpenFOAM names the folder
    # to 10 digits, rounded either way (the last two pairs: a step of 1.67e-7).
    case = _case_with_umean_at(tmp_path, t_start, folder)
    control = case / "cfd" / "system" / "controlDict"
    control.write_text("deltaT 1.6666666666666668e-07;\n" + control.read_text())
    with pytest.raises(SystemExit, match=r"averaging window is empty.*lmp -in pipe\.in.*--average T"):
        pipe.stats.main([str(case)])


def test_no_field_average_is_named_with_what_to_run(tmp_path):
    case = _case_with_umean_at(tmp_path, 4e-3, 4e-3)
    (case / "cfd" / "0.004" / "UMean").unlink()
    with pytest.raises(SystemExit, match=r"no time folder with UMean.*lmp -in pipe\.in"):
        pipe.stats.main([str(case)])


def test_the_report_names_what_could_not_be_computed_and_the_json_has_no_nan():
    import json
    nan = float("nan")
    out = dict(u_tau_gradient=nan, re_tau_stderr=nan, re_tau=300.0, re_tau_blasius=314.0, u_tau=4.5,
               sublayer_max_rel_error=nan, log_law_max_rel_error=0.1, tau_L=1e-5, tau_L_over_D_U=0.4, s0=nan)
    text = pipe.stats.report(out, "the wall shear stress", [40.0, 40.02], 3, {"R": 1e-3, "nu_f": 1.5e-5})
    assert "nan" not in text.lower()
    assert "fewer than 2 samples" in text and "no gradient" in text and "does not resolve the viscous sublayer" in text
    assert "never crosses zero" in text and "10.0 % of the log law" in text
    safe = json.dumps(pipe.stats._json_safe(dict(out, y=[1.0, nan], w=(nan,), d={"a": nan})), allow_nan=False)
    assert json.loads(safe)["y"] == [1.0, None] and json.loads(safe)["d"] == {"a": None}


def test_reichardt_profile_follows_the_sublayer_and_the_log_law():
    # Reichardt (1951): U+ -> y+ at the wall (1e-3 at y+ = 0.01) and within 3.5 % of the log law
    # ln(y+)/0.41 + 5.2 over 50 <= y+ <= 300 (his fit's constant tends to 5.0: 3.1 % at y+ = 50,
    # 2.3 % at 300, from evaluating his formula).
    assert pipe.stats.reichardt(0.01) == pytest.approx(0.01, rel=1e-3)
    y = np.array([50.0, 100.0, 300.0])
    np.testing.assert_allclose(pipe.stats.reichardt(y), np.log(y) / 0.41 + 5.2, rtol=0.035)
    yp = np.geomspace(1, 300, 30)
    assert pipe.stats.profile_errors(yp, pipe.stats.reichardt(yp), 314.0) == pytest.approx((0.0, 0.0), abs=1e-15)
    mx, mean = pipe.stats.profile_errors(yp, 1.1 * pipe.stats.reichardt(yp), 314.0)
    assert mx == pytest.approx(0.1, rel=1e-12) and mean == pytest.approx(0.1, rel=1e-12)


def test_window_halves_show_a_drift_that_batch_means_hide():
    # tau_w,x = -(1 + t/10) over 0 <= t <= 10 (OpenFOAM's sign: against the flow): the halves'
    # means are 1.25 and 1.75 exactly for a 1000-sample ramp split 500/500 (to 1e-3)
    t = np.linspace(0, 10, 1000)
    stress = np.zeros((len(t), 3))
    stress[:, 0] = -(1 + t / 10)
    lo, hi = pipe.stats.window_halves(t, stress, 0, 10)
    assert lo == pytest.approx(np.sqrt(1.25), rel=1e-3) and hi == pytest.approx(np.sqrt(1.75), rel=1e-3)
    assert all(map(np.isnan, pipe.stats.window_halves(t, stress, 20, 30)))


def test_correlated_error_counts_independent_samples():
    rng = np.random.default_rng(7)
    n, dt = 20000, 0.01
    t = np.arange(n) * dt
    # white noise on tau_w,x = -1: the error of the mean is sigma/sqrt(N) (halved for u_tau), N_eff ~ N
    stress = np.zeros((n, 3))
    stress[:, 0] = -1 + 0.1 * rng.standard_normal(n)
    rel, tau_int, n_eff = pipe.stats.correlated_error(t, stress)
    assert rel == pytest.approx(0.5 * 0.1 / np.sqrt(n), rel=0.2) and n_eff == pytest.approx(n, rel=0.2)
    # AR(1), x_k = 0.9 x_(k-1) + noise: rho_k = 0.9^k, integral time sum_k 0.9^k dt - dt/2 = 9.5 dt
    # (the trapezoid from 0), so N_eff = T/(19 dt): within 25 % (one realisation)
    x = np.zeros(n)
    for k in range(1, n):
        x[k] = 0.9 * x[k - 1] + 0.05 * rng.standard_normal()
    stress[:, 0] = -1 + x
    rel, tau_int, n_eff = pipe.stats.correlated_error(t, stress)
    assert tau_int == pytest.approx(9.5 * dt, rel=0.25) and n_eff == pytest.approx(n / 19, rel=0.25)
    assert rel == pytest.approx(0.5 * np.std(x) * np.sqrt(19 / n), rel=0.15)
    # anticorrelated noise (x_k = e_k - e_(k-1), rho_1 = -0.5): the trapezoid alone would give
    # tau_int = dt/3 (N_eff = 1.5 N, more samples than there are); the floor dt/2 keeps N_eff at N
    e = rng.standard_normal(n + 1)
    stress[:, 0] = -1 + 0.1 * (e[1:] - e[:-1])
    rel, tau_int, n_eff = pipe.stats.correlated_error(t, stress)
    assert tau_int == pytest.approx(dt / 2, rel=1e-9) and n_eff == pytest.approx(n, rel=1e-3)
    assert all(map(np.isnan, pipe.stats.correlated_error(t[:5], stress[:5])))
    # a steady record (a laminar run): no error and every sample independent, not 0/0
    stress[:, 0] = -1.0
    rel, tau_int, n_eff = pipe.stats.correlated_error(t, stress)
    assert rel == 0 and tau_int == pytest.approx(dt / 2) and n_eff == pytest.approx(n, rel=1e-3)


def test_centre_velocity_is_the_axis_not_the_last_bin():
    # U = 1 - (r/R)^2 on a cloud of points: the cells within 0.1 R of the axis average to
    # 1 - <r^2>/R^2 = 1 - 0.005 (uniform in area), within 1e-3 for 200 points
    rng = np.random.default_rng(3)
    r, th = np.sqrt(rng.uniform(0, 1, 20000)), rng.uniform(0, 2 * np.pi, 20000)
    c = np.column_stack([np.zeros_like(r), r * np.cos(th), r * np.sin(th)])
    u = np.zeros_like(c)
    u[:, 0] = 1 - r ** 2
    assert pipe.stats.centre_velocity(c, u, 1.0) == pytest.approx(0.995, abs=1e-3)
    # without a cell near the axis the four nearest
    far = r > 0.5
    assert pipe.stats.centre_velocity(c[far], u[far], 1.0) == pytest.approx(0.75, abs=0.01)


def test_gradient_history_reads_re_tau_over_windows_of_the_whole_run():
    # the Blasius gradient g = 2 u_tau^2/R for u_tau = 1 in the first window, 1.1 in the second
    # (the step's last corrector counts): Re_tau = u_tau R/nu = 1000 and 1100 exactly
    R, nu, tau_e = 1e-3, 1e-6, 1e-3
    log = []
    for k in range(10):
        t = (k + 0.5) * 0.5e-3
        u = 1.0 if t < 2.5e-3 else 1.1
        log += [f"Time = {t}", "pressure gradient = 123", f"pressure gradient = {2 * u * u / R}"]
    h = pipe.stats.gradient_history("\n".join(log), tau_e, R, nu, window_plus=2.5)
    assert h["t_plus"] == [1.25, 3.75] and h["re_tau"] == pytest.approx([1000, 1100], rel=1e-12)
    assert pipe.stats.gradient_history("no solver output", tau_e, R, nu) == {"t_plus": [], "re_tau": []}
