"""Flow statistics of the periodic pipe LES (the paper's §3.2-3.3, Figs. 3-4): the mean velocity
profile U+(y+) from OpenFOAM's fieldAverage (averaged over the pipe's length and circumference
here), u_tau and Re_tau from the wall shear stress averaged over the same window (the case's
wallShear function object; the mean pressure gradient of meanVelocityForce is reported beside it),
and the centreline autocorrelation rho(s) with its integral time scale tau_L = int_0^s0 rho ds
(eq. 25, s0 the first zero crossing).

    /usr/bin/python3 -m jkrflow.pipe.stats CASE [--time T] [-o DIR]
"""
import argparse
import json
import math
import pathlib
import re

import numpy as np

KAPPA, B = 0.41, 5.2          # the log law's usual constants (the paper's figure: 2.5 ln y+ + 5.5)


def law_of_the_wall(y_plus):
    """U+ = y+ below the crossing of the two laws (y+ ~ 11), ln(y+)/kappa + B above."""
    y = np.asarray(y_plus, dtype=float)
    log = np.log(np.maximum(y, 1e-300)) / KAPPA + B
    return np.where(y < log, y, log)


def reichardt(y_plus):
    """Reichardt's (1951) mean profile of wall turbulence, one smooth fit from the wall through the
    log region: U+ = ln(1 + kappa y+)/kappa + 7.8 (1 - exp(-y+/11) - (y+/11) exp(-y+/3)),
    kappa = 0.41. It follows U+ = y+ in the sublayer and the log law above y+ ~ 30."""
    y = np.asarray(y_plus, dtype=float)
    return np.log1p(KAPPA * y) / KAPPA + 7.8 * (1 - np.exp(-y / 11) - y / 11 * np.exp(-y / 3))


def profile_errors(y_plus, u_plus, re_tau, lo=5.0, hi_frac=0.8):
    """The largest and the mean relative deviation of U+ from Reichardt's profile over
    lo < y+ < hi_frac Re_tau; (nan, nan) when no bin lies there."""
    y, u = np.asarray(y_plus), np.asarray(u_plus)
    band = (y > lo) & (y < hi_frac * re_tau)
    if not band.any():
        return float("nan"), float("nan")
    rel = np.abs(u[band] / reichardt(y[band]) - 1)
    return float(rel.max()), float(rel.mean())


def log_gradients(log_text):
    """(t, g) of every "pressure gradient = g" line of a solver log (one per corrector), t the
    step's "Time = t"; lines before the first step are skipped."""
    out, t = [], None
    for line in log_text.splitlines():
        if line.startswith("Time = "):
            t = float(line.split()[2])
        elif t is not None and "pressure gradient = " in line:
            out.append((t, float(line.rsplit("=", 1)[1])))
    return out


def pressure_gradients(log_text, t_start=-np.inf):
    """The kinematic mean pressure gradients meanVelocityForce applied (one per corrector) in the
    time steps after t_start (the solver's "Time = t" lines)."""
    return np.array([g for t, g in log_gradients(log_text) if t > t_start])


def gradient_history(log_text, tau_e, R, nu, window_plus=2.5):
    """Re_tau from the mean pressure gradient over consecutive windows of window_plus t+ of the
    whole run (spin-up included; t+ = t/tau_e): how far a spin-up has settled, which the
    averaging window's wall shear alone cannot show. Returns {"t_plus": window centres,
    "re_tau": ...}, empty lists without gradients in the log."""
    last = dict(log_gradients(log_text))   # per step, its last corrector's gradient
    t_step, g_step = list(last), list(last.values())
    if not t_step:
        return {"t_plus": [], "re_tau": []}
    tp, g = np.asarray(t_step) / tau_e, np.asarray(g_step)
    k = np.floor(tp / window_plus).astype(int)
    out = {"t_plus": [], "re_tau": []}
    for b in np.unique(k):
        sel = k == b
        if sel.sum() < 2 or np.mean(g[sel]) <= 0:
            continue
        out["t_plus"].append(float((b + 0.5) * window_plus))
        out["re_tau"].append(float(friction_velocity(np.mean(g[sel]), R) * R / nu))
    return out


def friction_velocity(gradient, R):
    """u_tau = sqrt(g R/2): the wall shear balances the driving gradient in a periodic pipe."""
    return np.sqrt(np.asarray(gradient) * R / 2)


def read_wall_shear(folder):
    """The area-averaged wall shear stress series of a surfaceFieldValue function object
    (postProcessing/<name>/<start time>/surfaceFieldValue*.dat, one folder per start of the
    solver): (times, stress (n, 3)), sorted by time. A later start (a restart from an earlier
    time) replaces every row of the earlier ones from its start time on."""
    from jkrflow import foam
    rows = {}
    for d in foam.time_folders(folder):
        start = float(d.name)
        rows = {t: v for t, v in rows.items() if t < start}
        for f in sorted(d.glob("surfaceFieldValue*.dat")):
            for line in f.read_text().splitlines():
                if not line.strip() or line.startswith("#"):
                    continue
                w = line.replace("(", " ").replace(")", " ").split()
                rows[float(w[0])] = [float(x) for x in w[1:4]]
    t = np.array(sorted(rows))
    return t, np.array([rows[k] for k in t]).reshape(len(t), 3)


def wall_friction_velocity(times, stress, t0=-np.inf, t1=np.inf, batches=10):
    """u_tau = sqrt(|<tau_w,x>|) over t0 <= t <= t1 (tau_w kinematic, the x component: the flow's
    direction; OpenFOAM's points against the flow) and its standard error from batch means (the
    window in `batches` equal parts; each batch mean is taken as independent, so batches should be
    longer than the wall's correlation time). Returns (u_tau, its standard error, samples)."""
    t = np.asarray(times)
    tau = np.asarray(stress)[:, 0]
    sel = (t >= t0) & (t <= t1)
    n = int(sel.sum())
    if n == 0:
        return float("nan"), float("nan"), 0
    mean = abs(float(np.mean(tau[sel])))
    u = np.sqrt(mean)
    nb = min(batches, n)
    means = [np.mean(b) for b in np.array_split(tau[sel], nb)]
    err = float(np.std(means, ddof=1) / np.sqrt(nb)) if nb > 1 else float("nan")
    return float(u), err / (2 * u), n   # d sqrt(x) = dx / (2 sqrt(x))


def correlated_error(times, stress, t0=-np.inf, t1=np.inf):
    """The standard error of u_tau over t0 <= t <= t1 allowing for the correlation of the wall shear
    stress in time: the mean of tau_w,x has the error sigma sqrt(2 tau_int/T) (T the window,
    tau_int the integral time scale of its autocorrelation, to the first zero crossing), i.e.
    N_eff = T/(2 tau_int) independent samples. Returns (relative error of u_tau, tau_int, N_eff);
    NaN with fewer than 10 samples. With N_eff below ~5 the estimate is itself rough."""
    t = np.asarray(times)
    sel = (t >= t0) & (t <= t1)
    if sel.sum() < 10:
        return float("nan"), float("nan"), float("nan")
    x, ts = np.asarray(stress)[sel, 0], t[sel]
    dt = float(np.median(np.diff(ts)))
    T = float(ts[-1] - ts[0]) + dt
    if not np.std(x) > 0:   # a steady record (laminar): no fluctuation, every sample the same
        return 0.0, dt / 2, T / dt
    lag, rho = autocorrelation(x, dt)
    tau_int, _ = integral_time_scale(lag, rho)
    tau_int = max(tau_int, dt / 2)   # white noise: each sample independent
    rel = float(np.std(x) * np.sqrt(2 * tau_int / T) / abs(np.mean(x)))
    return rel / 2, tau_int, T / (2 * tau_int)   # d sqrt(x)/sqrt(x) = dx/(2x)


def window_halves(times, stress, t0=-np.inf, t1=np.inf):
    """u_tau over the first and the second half of the window t0 <= t <= t1: their difference
    shows a drift (a spin-up too short) that batch means taken as independent do not."""
    t = np.asarray(times)
    sel = (t >= t0) & (t <= t1)
    if sel.sum() < 2:
        return float("nan"), float("nan")
    tau = np.asarray(stress)[sel, 0]
    h = len(tau) // 2
    return float(np.sqrt(abs(np.mean(tau[:h])))), float(np.sqrt(abs(np.mean(tau[h:]))))


def wall_distance(centres, R, n_theta=None, theta0=math.pi / 4):
    """Distance of points from the pipe wall: R - r for a round wall, or, for the O-grid's faceted
    wall (n_theta planar faces between wall points at theta0 + 2 pi j/n_theta, jkrflow.pipe.mesh),
    the distance to the plane of the facet the point faces: R cos(pi/n) - r cos(theta - theta_c).
    The facets lie up to R (pi/n)^2/2 inside the circle, a tenth of the first cell's height at
    wall resolution."""
    r = np.hypot(centres[:, 1], centres[:, 2])
    if not n_theta:
        return R - r
    theta = np.arctan2(centres[:, 2], centres[:, 1])
    step = 2 * math.pi / n_theta
    centre = theta0 + (np.floor((theta - theta0) / step) + 0.5) * step
    return R * math.cos(math.pi / n_theta) - r * np.cos(theta - centre)


def wall_profile(centres, u_mean, R, u_tau, nu, nbins=40, n_theta=None):
    """U+(y+) averaged over cells in bins of y, the wall distance (wall_distance; log-spaced in y+
    from the wall cells to the centre): returns (y+, U+, cells per bin) for the non-empty bins."""
    yp = wall_distance(centres, R, n_theta) * u_tau / nu
    edges = np.geomspace(max(yp.min(), 1e-3) * 0.999, yp.max() * 1.001, nbins + 1)
    k = np.clip(np.searchsorted(edges, yp) - 1, 0, nbins - 1)
    count = np.bincount(k, minlength=nbins)
    ysum = np.bincount(k, weights=yp, minlength=nbins)
    usum = np.bincount(k, weights=u_mean[:, 0] / u_tau, minlength=nbins)
    keep = count > 0
    return ysum[keep] / count[keep], usum[keep] / count[keep], count[keep]


def centre_velocity(centres, u_mean, R, radius=0.1, at_least=4):
    """The mean axial velocity on the axis: over the cells within radius*R of it (at least the
    `at_least` nearest). Not the last y+ bin, whose cells reach out to y ~ 0.9 R, where U is
    0.5 % below the centre's at Re_tau ~ 300."""
    r = np.hypot(centres[:, 1], centres[:, 2])
    sel = r < radius * R
    if sel.sum() < at_least:
        sel = np.argsort(r)[:at_least]
    return float(np.mean(u_mean[sel, 0]))


def autocorrelation(signal, dt, max_lag=None):
    """rho(s) = <u'(t) u'(t+s)>/<u'^2> of a uniformly sampled signal (mean removed), s = 0, dt, ..."""
    u = np.asarray(signal, dtype=float) - np.mean(signal)
    n = len(u)
    m = n // 2 if max_lag is None else min(max_lag, n - 1)
    rho = np.array([np.dot(u[: n - k], u[k:]) / (n - k) for k in range(m + 1)]) / np.dot(u, u) * n
    return np.arange(m + 1) * dt, rho


def integral_time_scale(s, rho):
    """tau_L = int_0^s0 rho ds (trapezoid), s0 the first zero crossing (interpolated)."""
    neg = np.nonzero(rho <= 0)[0]
    if len(neg) == 0:
        return float(np.trapz(rho, s)), float("nan")
    j = neg[0]
    s0 = s[j - 1] + (s[j] - s[j - 1]) * rho[j - 1] / (rho[j - 1] - rho[j])
    return float(np.trapz(np.append(rho[:j], 0.0), np.append(s[:j], s0))), float(s0)


def read_probe(path):
    """An OpenFOAM probes file of a vector field: (times, values (n, nprobes, 3))."""
    t, v = [], []
    for line in pathlib.Path(path).read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        w = line.replace("(", " ").replace(")", " ").split()
        t.append(float(w[0]))
        v.append([float(x) for x in w[1:]])
    v = np.array(v)
    return np.array(t), v.reshape(len(t), -1, 3)


def dns_reference(p):
    """The DNS reference Profile at the case's bulk Reynolds number, or None outside the DNS range."""
    from jkrflow import pipe
    try:
        return pipe.dns.at_bulk_reynolds(p["U"] * p["D"] / p["nu_f"])
    except ValueError:
        return None


def write_figures(stats, p, dest):
    """velocity_profile.png (Fig. 3, with the DNS reference and the rms) and, with the probe,
    autocorrelation.png (Fig. 4)."""
    from jkrflow import plot
    plot.velocity_profile(stats, ref=dns_reference(p)).savefig(dest / "velocity_profile.png", dpi=150)
    if "rho" in stats:
        plot.autocorrelation(stats, p["D"], p["U"]).savefig(dest / "autocorrelation.png", dpi=150)


def write_h5(path, stats):
    """The statistics as /flow of the run's HDF5 file (replaced if present)."""
    import h5py
    with h5py.File(path, "a") as f:
        if "flow" in f:
            del f["flow"]
        g = f.create_group("flow")
        for k, v in stats.items():
            if isinstance(v, dict):   # the DNS comparison, the Re_tau history: a subgroup
                sub = g.create_group(k)
                for kk, vv in v.items():
                    if isinstance(vv, list):
                        sub.create_dataset(kk, data=np.asarray(vv, dtype=float))
                    else:
                        sub.attrs[kk] = vv
            elif isinstance(v, list):
                g.create_dataset(k, data=np.asarray(v))
            else:
                g.attrs[k] = v


def main(argv=None):
    from jkrflow import foam, pipe
    ap = argparse.ArgumentParser(prog="jkrflow.pipe.stats", description=__doc__.split("\n\n")[0])
    ap.add_argument("case")
    ap.add_argument("--time", help="the time folder with UMean (default: the latest)")
    ap.add_argument("-o", "--output", help="folder for flow_stats.json (default: the case)")
    a = ap.parse_args(argv)
    case = pathlib.Path(a.case)
    cfd = case / "cfd"
    p = json.loads((case / "params.json").read_text())["physical"]
    times = [d for d in foam.time_folders(cfd) if (d / "UMean").exists()]
    if not times:
        raise SystemExit(f"jkrflow.pipe.stats: {cfd} has no time folder with UMean: the field average starts at "
                         "the end of the spin-up, so run the coupled run (lmp -in pipe.in) first, or write the "
                         "case with 'pipe.case --average T' to average T t+ of single-phase flow after the spin-up")
    tdir = cfd / a.time if a.time else times[-1]
    if not (tdir / "UMean").exists():
        raise SystemExit(f"jkrflow.pipe.stats: {tdir} holds no UMean (times with one: {[d.name for d in times]})")
    # The gradient over the averaging window of UMean (fieldAverage's timeStart), from the solver
    # output: the coupled run's (LAMMPS's screen, log.run) or the standalone run's.
    control = (cfd / "system" / "controlDict").read_text()
    m = re.search(r"fieldAverage\s*\{[^}]*?timeStart\s+([-+0-9.eE]+)", control)
    t_start = float(m.group(1)) if m else -np.inf
    t_end = float(tdir.name)
    # Time folders are named to OpenFOAM's write precision (10 digits here), timeStart exactly: a
    # window shorter than half a step is empty.
    m = re.search(r"^\s*deltaT\s+([-+0-9.eE]+)\s*;", control, re.M)
    half_step = 0.5 * float(m.group(1)) if m else 1e-9 * abs(t_end)
    tau_e = p["D"] / p["U"]
    window = [max(t_start, 0.0) / tau_e, t_end / tau_e]
    if not t_end > t_start + half_step:
        raise SystemExit(f"jkrflow.pipe.stats: the averaging window is empty: UMean at t = {t_end:g} s is where the "
                         f"field average starts (t+ = {window[0]:g}). Run the coupled run (lmp -in pipe.in) to add "
                         "samples, or write the case with 'pipe.case --average T' for T t+ of single-phase averaging")
    if not (tdir / "C").exists():
        foam.run("postProcess", cfd, ["-func", "writeCellCentres", "-time", tdir.name])
    centres = foam.read_vector_field(tdir / "C")
    u_mean = foam.read_vector_field(tdir / "UMean")
    logs = "".join(f.read_text() for f in [case / "log.run"] + sorted(cfd.glob("log.spinup*")) if f.exists())
    g = pressure_gradients(logs, t_start)
    g_avg = float(np.mean(g)) if len(g) else float("nan")
    u_tau_gradient = float(friction_velocity(g_avg, p["R"]))
    shear = cfd / "postProcessing" / "wallShear"
    if shear.exists():
        t, tau = read_wall_shear(shear)
        u_tau, u_tau_err, n_wall = wall_friction_velocity(t, tau, t_start, t_end)
        halves = [u * p["R"] / p["nu_f"] for u in window_halves(t, tau, t_start, t_end)]
        corr_rel, tau_int, n_eff = correlated_error(t, tau, t_start, t_end)
        source = "the wall shear stress"
        if n_wall == 0:
            raise SystemExit(f"jkrflow.pipe.stats: no wall shear stress sample in the averaging window t+ = "
                             f"{window[0]:g} .. {window[1]:g} ({shear}; sampled every executeInterval CFD steps, "
                             "cfd/system/controlDict): average longer (a longer coupled run, or pipe.case --average T)")
    elif len(g):
        u_tau, u_tau_err, n_wall = u_tau_gradient, float("nan"), 0
        halves = [float("nan"), float("nan")]
        corr_rel, tau_int, n_eff = float("nan"), float("nan"), float("nan")
        source = "the mean pressure gradient (the case has no wallShear series)"
    else:
        raise SystemExit(f"jkrflow.pipe.stats: {case} has neither a wall shear series ({shear}) nor solver logs with "
                         "the mean pressure gradient (log.run, cfd/log.spinup*): u_tau cannot be measured")
    n_theta = json.loads((case / "params.json").read_text()).get("mesh", {}).get("n_theta")
    yp, up, _ = wall_profile(centres, u_mean, p["R"], u_tau, p["nu_f"], n_theta=n_theta)
    re_tau = u_tau * p["R"] / p["nu_f"]
    band = (yp > 30) & (yp < 0.3 * re_tau)   # the log region the issue checks U+ in
    law_err = float(np.max(np.abs(up[band] / law_of_the_wall(yp[band]) - 1))) if band.any() else float("nan")
    sub = yp < 5                              # the viscous sublayer: U+ = y+
    sublayer_err = float(np.max(np.abs(up[sub] / yp[sub] - 1))) if sub.any() else float("nan")
    prof_max, prof_mean = profile_errors(yp, up, re_tau)
    extra = {"profile_max_rel_error": prof_max, "profile_mean_rel_error": prof_mean,
             "U_centre_over_U_bulk": centre_velocity(centres, u_mean, p["R"]) / p["U"]}
    if (tdir / "UPrime2Mean").exists():   # the streamwise rms, binned like U+
        # the bins average <u'u'> (the variance), then the root: the rms of the bin, not the mean
        # of the cells' rms. (UPrime2Mean holds the resolved fluctuations only; the SGS part,
        # small on a wall-resolving mesh, is not added.)
        uu = np.zeros_like(u_mean)
        uu[:, 0] = foam.read_symm_tensor_field(tdir / "UPrime2Mean")[:, 0]
        _, up2, _ = wall_profile(centres, uu, p["R"], u_tau, p["nu_f"], n_theta=n_theta)
        rp = np.sqrt(np.maximum(up2 / u_tau, 0.0))   # wall_profile divided by u_tau once: <uu>/u_tau^2
        k = int(np.argmax(rp))
        extra.update(u_rms_plus=rp.tolist(), u_rms_plus_peak=float(rp[k]), u_rms_plus_peak_y_plus=float(yp[k]))
    out = {"time": t_end, "gradient": g_avg, "u_tau": u_tau, "u_tau_stderr": u_tau_err, "u_tau_source": source,
           "u_tau_gradient": u_tau_gradient, "wall_samples": n_wall, "window_t_plus": window, "re_tau": re_tau,
           "re_tau_stderr": u_tau_err * p["R"] / p["nu_f"], "re_tau_halves": halves,
           "re_tau_stderr_correlated": corr_rel * u_tau * p["R"] / p["nu_f"],
           "wall_shear_tau_int_t_plus": tau_int / tau_e, "wall_shear_n_eff": n_eff,
           "re_tau_blasius": pipe.case.blasius_re_tau(p["U"] * p["D"] / p["nu_f"]),
           "log_law_max_rel_error": law_err, "sublayer_max_rel_error": sublayer_err,
           "y_plus": yp.tolist(), "U_plus": up.tolist(),
           "re_tau_history_gradient": gradient_history(logs, tau_e, p["R"], p["nu_f"]), **extra}
    ref = dns_reference(p)
    if ref is not None:   # the fidelity against the pipe DNS at this Re_b
        out["dns"] = pipe.dns.fidelity(yp, up, re_tau, ref, extra.get("u_rms_plus"), extra["U_centre_over_U_bulk"])
    probe = sorted((cfd / "postProcessing" / "centreline").glob("*/U"))
    if probe:
        t, v = read_probe(probe[-1])
    if probe and len(t) < 10:
        out["probe_samples"] = len(t)
    elif probe:
        s, rho = autocorrelation(v[:, 0, 0], t[1] - t[0])
        tau, s0 = integral_time_scale(s, rho)
        out.update(tau_L=tau, tau_L_over_D_U=tau * p["U"] / p["D"], s0=s0, s=s.tolist(), rho=rho.tolist())
    dest = pathlib.Path(a.output or case)
    dest.mkdir(parents=True, exist_ok=True)
    (dest / "flow_stats.json").write_text(json.dumps(_json_safe(out), allow_nan=False) + "\n")
    write_figures(out, p, dest)   # the autocorrelation figure only with rho
    if (case / "pipe.h5").exists():
        write_h5(case / "pipe.h5", out)
    print(report(out, source, window, n_wall, p) + f" -> {dest / 'flow_stats.json'}")


NO_GRADIENT = "n/a (no gradient in the logs: keep the coupled run's output as CASE/log.run)"


def _num(x, fmt, missing):
    """x formatted, or the reason it could not be computed."""
    return missing if x is None or not math.isfinite(x) else format(x, fmt)


def report(out, source, window, n_wall, p):
    """One paragraph of what pipe.stats measured; every value that could not be computed says why."""
    re_grad = out["u_tau_gradient"] * p["R"] / p["nu_f"]
    err = _num(out["re_tau_stderr"], ".1f", "n/a (fewer than 2 samples)" if "wall" in source else
               "n/a (none from the gradient)")
    h = out.get("re_tau_halves") or [math.nan, math.nan]
    drift = "" if not all(map(math.isfinite, h)) else f", {h[0]:.1f} and {h[1]:.1f} over the window's halves"
    ce, ne = out.get("re_tau_stderr_correlated"), out.get("wall_shear_n_eff")
    corr = "" if ce is None or not math.isfinite(ce) else (
        f" (+- {ce:.1f} allowing for the wall shear's correlation time, {out['wall_shear_tau_int_t_plus']:.2f} D/U: "
        f"{ne:.1f} independent samples" + ("; too few to trust the error: average longer" if ne < 5 else "") + ")")
    parts = [f"Re_tau = {out['re_tau']:.1f} +- {err}{corr}{drift} (Blasius {out['re_tau_blasius']:.1f}; u_tau = {out['u_tau']:.4g} "
             f"m/s from {source}, averaged over t+ = {window[0]:.2f} .. {window[1]:.2f}, {n_wall} samples; from the "
             f"mean pressure gradient: Re_tau = {_num(re_grad, '.1f', NO_GRADIENT)})",
             _num(100 * out["sublayer_max_rel_error"], ".1f", None) and
             f"U+ within {100 * out['sublayer_max_rel_error']:.1f} % of U+ = y+ for y+ < 5" or
             "U+ = y+ not checked (no cell centre below y+ = 5: the mesh does not resolve the viscous sublayer)",
             _num(100 * out["log_law_max_rel_error"], ".1f", None) and
             f"{100 * out['log_law_max_rel_error']:.1f} % of the log law for 30 < y+ < 0.3 Re_tau" or
             "the log law not checked (no cell centre in 30 < y+ < 0.3 Re_tau)"]
    if out.get("profile_max_rel_error") is not None and math.isfinite(out["profile_max_rel_error"]):
        parts.append(f"U+ within {100 * out['profile_max_rel_error']:.1f} % (mean {100 * out['profile_mean_rel_error']:.1f} %) "
                     "of Reichardt's profile for 5 < y+ < 0.8 Re_tau")
    if "U_centre_over_U_bulk" in out:
        parts.append(f"U_c/U_b = {out['U_centre_over_U_bulk']:.3f}")
    if "u_rms_plus_peak" in out:
        parts.append(f"peak u_x,rms+ = {out['u_rms_plus_peak']:.2f} at y+ = {out['u_rms_plus_peak_y_plus']:.1f}")
    d = out.get("dns")
    if d:
        def pct(x):
            return "n/a (no bin there)" if x is None or not math.isfinite(x) else f"{100 * x:.1f} %"
        parts.append(f"against the DNS ({d['source']}): Re_tau {100 * d['re_tau_rel_error']:+.1f} %, U+ within "
                     f"{pct(d['U_plus_log_band_max_rel_error'])} for 30 < y+ < 0.3 Re_tau and "
                     f"{pct(d['U_plus_max_rel_error'])} (mean {pct(d['U_plus_mean_rel_error'])}) for "
                     "5 < y+ < 0.8 Re_tau"
                     + (f", peak u_x,rms+ {100 * d['u_rms_plus_peak_rel_error']:+.1f} % "
                        f"(DNS {d['ref_u_rms_plus_peak']:.2f} at y+ = {d['ref_u_rms_plus_peak_y_plus']:.1f})"
                        if "u_rms_plus_peak_rel_error" in d else ""))
    else:
        parts.append("no DNS comparison (Re_b outside the pipe DNS range of jkrflow.pipe.dns)")
    if "probe_samples" in out:
        parts.append(f"no rho(s): the centreline record has {out['probe_samples']} samples (average longer)")
    if "tau_L" in out:
        parts.append("tau_L = " + _num(out["tau_L_over_D_U"], ".3f", "n/a") + " D/U"
                     + ("" if out.get("s0") is not None and math.isfinite(out["s0"]) else
                        " (rho(s) never crosses zero in the record: integrated over the whole record; average longer)"))
    return ", ".join(parts)


def _json_safe(x):
    """NaN and infinity are not JSON: they become null (in lists, tuples and dicts too)."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, (list, tuple)):
        return [_json_safe(v) for v in x]
    if isinstance(x, dict):
        return {k: _json_safe(v) for k, v in x.items()}
    return x


if __name__ == "__main__":
    main()
