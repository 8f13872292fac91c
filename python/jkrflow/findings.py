"""The findings of Haervig, Sorensen & Condra (2018) as checks on a reproduction sweep's summaries.

    /usr/bin/python3 -m jkrflow.findings SWEEP.json -o OUT

writes OUT/findings.md: for each finding the paper's words and figure, the runs it rests on, what
is measured here, the test, and a verdict: reproduced, partly, not reproduced, not reachable at
this scale, not resolved (the counts are too few for the test to decide), not run yet, a run
failed, or error. jkrflow.sweep writes the same file after every run when SWEEP.json has a
"findings" entry:

  "findings": {"scatter": {"summaries": DIR, "runs": [NAME, ...]},   (DIR relative to SWEEP.json)
               "mesh": [COARSE_RUN, FINE_RUN]}

The runs of each finding are the sweep's figure sets "stokes" (Ad = 0.05, lambda = 500, St_e
0.4-25.6: Table 2 rows 8-14), "adhesion" (St_e = 1, Ad = 0.001*2^x: rows 29-35), "nonadhesive"
(Ad = 0: rows 36-42) and "lambda" (lambda = 5000, Ad by eq. 24: rows 22-28); a run's St_e, Ad and
lambda are read from the sweep's entry.

The noise. One run is one realisation: another placement of the particles or another flow gives
other numbers. The scatter runs are n realisations of one run; sigma is their sample standard
deviation at their last headline time (absolute for the fractions, relative to the mean for the
mean size), known to n - 1 degrees of freedom, so the limits are Student's and the studentized
range's at that df, not the normal's:
- two runs differ where |difference| > t(0.975, n - 1) sqrt(2) sigma;
- k runs are "almost constant" where their range is within the 95 % point of the range of k
  draws (scipy.stats.studentized_range at df = n - 1);
- a claim tested on k runs or pairs at 95 % each holds where no more of them fail than a true
  claim would fail with 95 % probability (binomial: none of one, one of 2-7, two of 8-9).
Radial sections: counts per section are recovered from C_r/C and the total. Their scatter is
Poisson's times the dispersion D (variance over mean of the section counts across the scatter
runs, at least 1: particles in agglomerates and deposits move together). A profile is "almost
uniform" where no (pooled) section departs from 1 by more than TOL_UNIFORM beyond two of its
sigma; a peak or excess must exceed both two sigma and TOL_UNIFORM. Sections are pooled from the
centre until each expects MIN_EXPECTED effective counts (counts / D); with fewer the test does
not decide. The scatter was measured at one point (its runs') and time; it is taken to hold at
the others.

Time. At this scale a particle collides about TIME_FACTOR times less often than in the paper
(examples/pipe/REPRODUCTION.md, the design), so the paper's t+ corresponds here to about
TIME_FACTOR t+. A claim about a steady state after the paper's t+ = 80 cannot be tested in runs
of 100 t+: a run already steady is consistent with it (reproduced), one still changing is "not
reachable at this scale".
"""
import argparse
import json
import math
import pathlib
import sys

import numpy as np
from scipy import stats as sps

PAPER = "Haervig, Sorensen & Condra (2018)"
P = 0.95                  # each test's level
TOL_UNIFORM = 0.25        # how far C_r/C may depart from 1 and still be "almost uniform" (a reading)
MIN_EXPECTED = 5.0        # effective counts a (pooled) radial section needs
TOL_T = 0.5               # a record is "at" t+ when within this of it
TIME_FACTOR = 2.0         # the paper's t+ is here's TIME_FACTOR t+ (half the collision rate)
FIG5_ST = (0.8, 1.6, 3.2, 6.4, 12.8, 25.6)   # Fig. 5's panels (a)-(f)
UNIFORM_ST = (0.8, 25.6)                     # its lowest and highest St_e

REPRODUCED, PARTLY, NOT = "reproduced", "partly", "not reproduced"
UNREACHABLE, UNRESOLVED = "not reachable at this scale", "not resolved"
NOT_RUN, FAILED, ERROR = "not run yet", "a run failed", "error"
AGREES, DIFFERS = "agrees (as the paper's medium mesh)", "differs (as the paper's coarse mesh)"


class FindingsError(RuntimeError):
    pass


class Unresolved(FindingsError):
    """A value a test needs is not in a summary (a record missing, a zero)."""


# --- reading the summaries ---------------------------------------------------------------------

def at(sm, key, t):
    """The statistic `key` of a summary at the record nearest t+ = t (Unresolved if none is within TOL_T)."""
    tp = np.asarray(sm["stats"]["t_plus"])
    i = int(np.argmin(np.abs(tp - t)))
    if abs(tp[i] - t) > TOL_T:
        raise Unresolved(f"{sm['name']} has no record at t+ = {t:g}")
    return float(sm["stats"][key][i])


def mean_over(sm, key, t0, t1, step=5.0):
    return float(np.mean([at(sm, key, t) for t in np.arange(t0, t1 + 1e-9, step)]))


def radial_counts(sm, which, t):
    """Counts per radial section at the record nearest t, from C_r/C and the total:
    compute agglomerate's C_k is section k's count over its area (2k + 1) normalised by the mean
    of the section densities (its default, norm sections), so n_k = N C_k (2k + 1) / sum_j C_j
    (2j + 1), N the particles (which = "C_particles") or the agglomerates of two or more
    ("C_agglomerates", deposited ones included) at that record."""
    tp = np.asarray(sm["stats"]["t_plus"])
    i = int(np.argmin(np.abs(tp - t)))
    if abs(tp[i] - t) > TOL_T:
        raise Unresolved(f"{sm['name']} has no radial record at t+ = {t:g}")
    c = np.asarray(sm["radial"][which][i], dtype=float)
    total = sm["stats"]["n_particles" if which == "C_particles" else "n_agglomerates"][i]
    w = c * (2.0 * np.arange(len(c)) + 1.0)
    return total * w / w.sum() if w.sum() > 0 else np.zeros_like(c)


def group(entry, key):
    """A group's value in a summary or a sweep's run entry, rounded so that equal values compare equal."""
    return round(float((entry["settings"] if "settings" in entry else entry)["groups"][key]), 9)


# --- the noise ------------------------------------------------------------------------------------

def noise_of(realisations):
    """sigma, its degrees of freedom and the radial dispersion from realisations of one run."""
    n = len(realisations)
    if n < 2:
        raise FindingsError(f"the scatter needs two or more realisations (got {n})")
    t = min(sm["headline"][-1]["t_plus"] for sm in realisations)
    col = {k: np.array([at(sm, k, t) for sm in realisations])
           for k in ("fraction_in_agglomerates", "mean_size", "fraction_deposited")}
    disp = {}
    for which in ("C_particles", "C_agglomerates"):
        c = np.array([radial_counts(sm, which, t) for sm in realisations])
        m = c.mean(axis=0)
        ok = m >= MIN_EXPECTED
        disp[which] = max(1.0, float(np.mean(c.var(axis=0, ddof=1)[ok] / m[ok]))) if ok.any() else 1.0
    return {"fraction_in_agglomerates": float(np.std(col["fraction_in_agglomerates"], ddof=1)),
            "fraction_deposited": float(np.std(col["fraction_deposited"], ddof=1)),
            "mean_size_rel": float(np.std(col["mean_size"], ddof=1) / np.mean(col["mean_size"])),
            "df": n - 1, "dispersion": disp, "t_plus": t, "runs": [sm["name"] for sm in realisations]}


def diff_limit(noise, sigma):
    """The largest difference of two runs that is within the scatter."""
    return float(sps.t.ppf(0.5 + P / 2, noise["df"])) * math.sqrt(2.0) * sigma


def range_limit(noise, k, sigma):
    """The largest range of k runs that is within the scatter."""
    return float(sps.studentized_range.ppf(P, k, noise["df"])) * sigma if k > 1 else 0.0


def allowed_failures(k):
    """How many of k tests at level P a true claim fails with no more than 1 - P probability."""
    m = 0
    while sps.binom.sf(m, k, 1 - P) > 1 - P:
        m += 1
    return m


# --- the radial tests ---------------------------------------------------------------------------

def density(counts):
    n = np.asarray(counts, dtype=float)
    d = n / (2.0 * np.arange(len(n)) + 1.0)
    return d / d.mean() if d.mean() > 0 else d


def fmt_profile(counts):
    return " ".join(f"{v:.2f}" for v in density(counts))


def pooled(counts, lo, hi, D):
    """Sections lo..hi-1 pooled from the centre outwards until each expects MIN_EXPECTED effective
    counts under a uniform density: (observed, expected) arrays."""
    n = np.asarray(counts[lo:hi], dtype=float)
    area = 2.0 * np.arange(lo, hi) + 1.0
    e = n.sum() * area / area.sum()
    obs, exp, o_acc, e_acc = [], [], 0.0, 0.0
    for o_k, e_k in zip(n, e):
        o_acc, e_acc = o_acc + o_k, e_acc + e_k
        if e_acc / D >= MIN_EXPECTED:
            obs.append(o_acc)
            exp.append(e_acc)
            o_acc = e_acc = 0.0
    if e_acc > 0 and exp:   # an outer remainder joins the last pooled section
        obs[-1] += o_acc
        exp[-1] += e_acc
    return np.array(obs), np.array(exp)


def almost_uniform(counts, lo, hi, D):
    """(verdict, the largest departure beyond TOL_UNIFORM in its sigma, pooled sections): REPRODUCED
    where every pooled section of lo..hi-1 is within TOL_UNIFORM + 2 sigma of the uniform density,
    NOT where one is beyond, UNRESOLVED with fewer than two pooled sections."""
    obs, exp = pooled(counts, lo, hi, D)
    if len(obs) < 2:
        return UNRESOLVED, float("nan"), len(obs)
    rel = obs / exp - 1.0
    sigma = np.sqrt(D / exp)
    beyond = (np.abs(rel) - TOL_UNIFORM) / sigma
    return (REPRODUCED if beyond.max() <= 2.0 else NOT), float(beyond.max()), len(obs)


def excess(counts, inner, outer, D):
    """The density of the sections `inner` over that of `outer`, minus 1, and that excess over its
    counting sigma (D times Poisson's, from the counts expected under one density); (None, None)
    when either expects fewer than MIN_EXPECTED effective counts."""
    n = np.asarray(counts, dtype=float)
    area = 2.0 * np.arange(len(n)) + 1.0
    inner, outer = list(inner), list(outer)
    ni, no = n[inner].sum(), n[outer].sum()
    ai, ao = area[inner].sum(), area[outer].sum()
    ei, eo = (ni + no) * ai / (ai + ao), (ni + no) * ao / (ai + ao)
    if ei / D < MIN_EXPECTED or eo / D < MIN_EXPECTED:
        return None, None
    ex = (ni / ai) / (no / ao) - 1.0 if no > 0 else float("inf")
    return ex, ex / math.sqrt(D * (1.0 / ei + 1.0 / eo))


def peak_test(counts, inner, outer, D):
    """An excess of `inner` over `outer` that is both beyond 2 sigma and beyond TOL_UNIFORM."""
    ex, z = excess(counts, inner, outer, D)
    if ex is None:
        return UNRESOLVED, None, None
    return (REPRODUCED if z > 2.0 and ex > TOL_UNIFORM else NOT), ex, z


def no_peak_test(counts, inner, outer, D):
    """No excess of `inner` over `outer` beyond 2 sigma."""
    ex, z = excess(counts, inner, outer, D)
    if ex is None:
        return UNRESOLVED, None, None
    return (REPRODUCED if z <= 2.0 else NOT), ex, z


def pct(ex, z):
    return "too few" if ex is None else f"{100 * ex:+.0f} % ({z:+.1f}σ)"


# --- the findings -------------------------------------------------------------------------------

class Finding:
    def __init__(self, key, paper, figure, runs, measured="", test="", verdict=NOT_RUN, details=()):
        self.key, self.paper, self.figure, self.runs = key, paper, figure, list(runs)
        self.measured, self.test, self.verdict, self.details = measured, test, verdict, list(details)


def combine(parts):
    """One verdict from the verdicts of a finding's parts."""
    if not parts:
        return UNRESOLVED
    if all(p == REPRODUCED for p in parts):
        return REPRODUCED
    if any(p in (REPRODUCED, PARTLY) for p in parts):
        return PARTLY
    if any(p == NOT for p in parts):
        return NOT
    if all(p == UNREACHABLE for p in parts):
        return UNREACHABLE
    return UNRESOLVED


def count_verdict(passed, k):
    """k tests of one claim, `passed` of them passing."""
    if k - passed <= allowed_failures(k):
        return REPRODUCED
    return PARTLY if passed else NOT


def members(ctx, set_name, values=None, key=None):
    """The runs of a set (those with `key` in `values` when given) by their group value:
    {value: name}, and the names that are not finished and that failed."""
    runs = {}
    for n in ctx["sets"][set_name]:
        v = group(ctx["spec"][n], key) if key else n
        if values is None or any(math.isclose(v, x) for x in values):
            runs[v] = n
    missing = [n for n in runs.values() if n not in ctx["summaries"] and n not in ctx["failed"]]
    failed = [n for n in runs.values() if n in ctx["failed"]]
    return dict(sorted(runs.items())), missing, failed


def incomplete(f, missing, failed):
    """Marks a finding whose runs are not all finished; True if it is."""
    if failed:
        f.verdict = FAILED
        f.details.append(f"failed: {', '.join(failed)}")
    elif missing:
        f.verdict = NOT_RUN
        f.details.append(f"missing: {', '.join(missing)}")
    return bool(failed or missing)


def st_mean_size_peak(ctx, t=100.0):
    runs, missing, failed = members(ctx, "stokes", key="St_e")
    f = Finding("St: peak of the mean size", "the mean number of particles per agglomerate is highest at an "
                "intermediate St_e ≈ 6.4 (St_e 0.4-25.6, Ad = 0.05)", "Figs. 7, 9; §4", runs.values())
    sm, nz = ctx["summaries"], ctx["noise"]
    pts = {st: at(sm[n], "mean_size", t) for st, n in runs.items() if n in sm}
    if pts:
        f.measured = f"at t+ = {t:g}: " + ", ".join(f"{st:g}: {m:.2f}" for st, m in pts.items())
        half = {st: at(sm[n], "mean_size", t / TIME_FACTOR) for st, n in runs.items() if n in sm}
        f.details.append(f"at t+ = {t / TIME_FACTOR:g} (the paper's t+ = {t / TIME_FACTOR ** 2:g} at this scale's "
                         "collision rate): " + ", ".join(f"{st:g}: {m:.2f}" for st, m in half.items()))
    if incomplete(f, missing, failed):
        return f
    peak_st = max(pts, key=pts.get)
    peak, m64 = pts[peak_st], pts[6.4]
    tol = diff_limit(nz, nz["mean_size_rel"] * peak)
    near = peak_st == 6.4 or (peak_st in (3.2, 12.8) and peak - m64 <= tol)
    ends = (min(pts), max(pts))
    rises = all(m64 - pts[e] > tol for e in ends)
    f.verdict = REPRODUCED if near and rises else NOT
    f.measured += (f"; the largest at St_e = {peak_st:g}; 6.4 above St_e {ends[0]:g} by {m64 - pts[ends[0]]:+.2f} "
                   f"and above {ends[1]:g} by {m64 - pts[ends[1]]:+.2f}")
    f.test = (f"the largest at 6.4, or at 3.2 or 12.8 with 6.4 within the scatter of it, and 6.4 above both ends "
              f"by more than the scatter of a difference ({tol:.2f}: t·√2·σ, σ = "
              f"{100 * nz['mean_size_rel']:.1f} % of the mean size)")
    return f


def st_fraction_plateau(ctx, t=100.0):
    runs, missing, failed = members(ctx, "stokes", key="St_e")
    f = Finding("St: fraction in agglomerates against St_e", "the fraction of particles in agglomerates at "
                "t+ = 100 is almost independent of St_e up to St_e ≈ 6.4; above it, higher St_e gives a lower "
                "fraction", "Fig. 10; §4", runs.values())
    sm, nz = ctx["summaries"], ctx["noise"]
    pts = {st: at(sm[n], "fraction_in_agglomerates", t) for st, n in runs.items() if n in sm}
    if pts:
        f.measured = f"at t+ = {t:g}: " + ", ".join(f"{st:g}: {v:.3f}" for st, v in pts.items())
    if incomplete(f, missing, failed):
        return f
    s = nz["fraction_in_agglomerates"]
    low = [v for st, v in pts.items() if st <= 6.4]
    high = [v for st, v in pts.items() if st >= 6.4]
    spread, limit = max(low) - min(low), range_limit(nz, len(low), s)
    drop, tol = high[0] - high[-1], diff_limit(nz, s)
    plateau = REPRODUCED if spread <= limit else NOT
    falls = REPRODUCED if drop > tol and all(b <= a + tol for a, b in zip(high, high[1:])) else NOT
    f.measured += f"; range up to 6.4: {spread:.3f}; from 6.4 to 25.6: {-drop:+.3f}"
    f.test = (f"plateau: the range of the {len(low)} runs up to 6.4 within {limit:.3f} (the studentized range, "
              f"σ = {s:.4f}) [{plateau}]; fall: 25.6 below 6.4 by more than {tol:.3f} (t·√2·σ), no step up "
              f"beyond it [{falls}]")
    f.verdict = combine([plateau, falls])
    return f


def lambda_invariance(ctx, times=(25.0, 50.0, 75.0, 100.0)):
    soft, m1, f1 = members(ctx, "stokes", key="St_e")
    stiff, m2, f2 = members(ctx, "lambda", key="St_e")
    pairs = [(st, soft[st], stiff[st]) for st in stiff if st in soft]
    f = Finding("λ-invariance of the mean size", "λ = 500, Ad = 0.05 and λ = 5000, Ad = 0.05·10^(2/5) give almost "
                "the same mean size in time, for St_e 0.4-25.6", "Fig. 8", [n for _, a, b in pairs for n in (a, b)])
    sm, nz = ctx["summaries"], ctx["noise"]
    tol = diff_limit(nz, nz["mean_size_rel"])
    rows, passed = [], 0
    done = [(st, a, b) for st, a, b in pairs if a in sm and b in sm]
    for st, a, b in done:
        rel = float(np.mean([at(sm[b], "mean_size", t) / at(sm[a], "mean_size", t) - 1.0 for t in times]))
        passed += abs(rel) <= tol
        rows.append(f"St_e {st:g}: {100 * rel:+.1f} %")
    if rows:
        f.measured = ("λ 5000 against λ 500, the relative difference of the mean size averaged over t+ " +
                      ", ".join(f"{t:g}" for t in times) + ": " + ", ".join(rows))
    f.test = (f"each within t·√2·σ = {100 * tol:.1f} % (σ relative to the mean size); at most "
              f"{allowed_failures(len(pairs))} of {len(pairs)} outside")
    if incomplete(f, sorted(set(m1 + m2) & set(f.runs)), sorted(set(f1 + f2) & set(f.runs))):
        return f
    f.verdict = count_verdict(passed, len(pairs))
    f.details.append(f"{passed} of {len(pairs)} within")
    return f


def ad_fraction_range(ctx, t0=80.0, t1=100.0):
    runs, missing, failed = members(ctx, "adhesion", key="Ad")
    f = Finding("Ad: range of the fraction in agglomerates", "after t+ ≈ 80 the fraction in agglomerates runs "
                "from below 0.03 (Ad = 0.001) to above 0.7 (Ad = 0.064)", "Fig. 15; §4", runs.values())
    sm = ctx["summaries"]
    late = {ad: mean_over(sm[n], "fraction_in_agglomerates", t0, t1) for ad, n in runs.items() if n in sm}
    if late:
        f.measured = f"mean over t+ {t0:g}-{t1:g}: " + ", ".join(f"{ad:g}: {v:.3f}" for ad, v in late.items())
    (ad_lo, n_lo), (ad_hi, n_hi) = list(runs.items())[0], list(runs.items())[-1]
    f.test = (f"below 0.03 at Ad = {ad_lo:g}; above 0.7 at Ad = {ad_hi:g}, where a fraction that falls short and "
              f"still rises is not reachable at this scale (the paper's t+ 80 is here's {TIME_FACTOR * t0:g})")
    parts = []
    for ad, n, lower in ((ad_lo, n_lo, True), (ad_hi, n_hi, False)):
        if n not in sm:
            parts.append(FAILED if n in failed else NOT_RUN)
            continue
        v = late[ad]
        if lower:
            parts.append(REPRODUCED if v < 0.03 else NOT)
        elif v > 0.7:
            parts.append(REPRODUCED)
        else:
            rising = at(sm[n], "fraction_in_agglomerates", t1) > at(sm[n], "fraction_in_agglomerates", t0)
            parts.append(UNREACHABLE if rising else NOT)
        f.details.append(f"Ad = {ad:g}: {v:.4f} [{parts[-1]}]")
    f.verdict = FAILED if FAILED in parts else (NOT_RUN if NOT_RUN in parts else combine(parts))
    return f


def _steady(ctx, key, stat, paper, figure, t0, t1=100.0):
    runs, missing, failed = members(ctx, "adhesion", key="Ad")
    f = Finding(key, paper, figure, runs.values())
    sm, nz = ctx["summaries"], ctx["noise"]
    rows, passed = [], 0
    for ad, n in runs.items():
        if n not in sm:
            continue
        a, b = at(sm[n], stat, t0), at(sm[n], stat, t1)
        tol = diff_limit(nz, nz["fraction_in_agglomerates"] if stat.startswith("fraction") else nz["mean_size_rel"] * b)
        passed += abs(b - a) <= tol
        rows.append(f"{ad:g}: {a:.3f} → {b:.3f} ({b - a:+.3f}{'' if abs(b - a) <= tol else ', changing'})")
    if rows:
        f.measured = f"t+ {t0:g} → {t1:g}: " + ", ".join(rows)
    f.test = (f"each change within the scatter of a difference (t·√2·σ), at most {allowed_failures(len(runs))} of "
              f"{len(runs)} outside; a set still changing is not reachable at this scale: the paper's t+ "
              f"{t0:g} is here's {TIME_FACTOR * t0:g}, beyond the runs")
    if incomplete(f, missing, failed):
        return f
    v = count_verdict(passed, len(runs))
    f.verdict = REPRODUCED if v == REPRODUCED else UNREACHABLE
    f.details.append(f"{passed} of {len(runs)} steady")
    return f


def ad_fraction_steady(ctx):
    return _steady(ctx, "Ad: fraction steady after t+ ≈ 80", "fraction_in_agglomerates",
                   "the fraction in agglomerates is independent of time after t+ ≈ 80, for every Ad", "Fig. 15", 80.0)


def ad_mean_size_steady(ctx):
    return _steady(ctx, "Ad: mean size steady after t+ ≈ 90", "mean_size", "the mean number of particles per "
                   "agglomerate is constant in time after t+ ≈ 90, for every Ad", "Fig. 16", 90.0)


def ad0_fraction(ctx, t0=80.0, t1=100.0):
    runs, missing, failed = members(ctx, "nonadhesive", key="St_e")
    f = Finding("Ad = 0: fraction in agglomerates below 0.003", "non-adhesive particles (Ad = 0) still form a "
                "few agglomerates in resolved collisions: below 0.003", "§3.5", runs.values())
    sm = ctx["summaries"]
    parts, rows = [], []
    for st, n in runs.items():
        if n not in sm:
            continue
        v = mean_over(sm[n], "fraction_in_agglomerates", t0, t1)
        N = at(sm[n], "n_particles", t1)
        sigma = math.sqrt(2.0 * v * N) / N   # pairs, Poisson: n = v N particles in n / 2 pairs
        parts.append(REPRODUCED if v < 0.003 else (NOT if v - 2 * sigma > 0.003 else UNRESOLVED))
        rows.append(f"St_e {st:g}: {v:.4f} (largest {max(sm[n]['stats']['fraction_in_agglomerates']):.4f})")
    if rows:
        f.measured = f"mean over t+ {t0:g}-{t1:g}: " + ", ".join(rows)
    f.test = ("every run's mean below 0.003; above it by more than two counting sigma (pairs, Poisson) is not "
              "reproduced, in between does not decide")
    if not incomplete(f, missing, failed):
        f.verdict = NOT if NOT in parts else (REPRODUCED if all(v == REPRODUCED for v in parts) else UNRESOLVED)
    return f


def radial_regimes(ctx, t=100.0):
    runs, missing, failed = members(ctx, "adhesion", values=(0.002, 0.016, 0.064), key="Ad")
    f = Finding("Ad: three radial regimes of the agglomerates", "agglomerates collect towards the centre with a "
                "maximum at 0.2 < r/R < 0.3 and no wall peak at Ad = 0.002; almost uniform at Ad = 0.016; almost "
                "uniform with an accumulation at the wall (deposits) at high Ad (0.064)", "Fig. 17; §4", runs.values())
    sm, D = ctx["summaries"], ctx["noise"]["dispersion"]["C_agglomerates"]
    f.test = (f"agglomerate counts per section at t+ = {t:g}, dispersion D = {D:.2f}. Ad 0.002: r/R < 0.4 denser "
              "than 0.4-0.9 (beyond 2σ and TOL_UNIFORM), the wall section not denser than the rest beyond 2σ, "
              "section 0.2-0.3 not below another inside 0.9 beyond 2σ; Ad 0.016: almost uniform over all "
              "sections; Ad 0.064: the wall section denser than the rest (2σ and TOL_UNIFORM), almost uniform "
              f"inside 0.9 (TOL_UNIFORM = {TOL_UNIFORM})")
    parts, rows = [], []
    for ad, n in runs.items():
        if n not in sm:
            continue
        c = radial_counts(sm[n], "C_agglomerates", t)
        nb = len(c)
        f.details.append(f"Ad = {ad:g} ({n}): {c.sum():.0f} agglomerates; C_r/C by section: {fmt_profile(c)}")
        if math.isclose(ad, 0.002):
            v1, ex, z = peak_test(c, range(0, 4), range(4, nb - 1), D)
            v2, wex, wz = no_peak_test(c, [nb - 1], range(0, nb - 1), D)
            # 0.2-0.3 the densest: no section inside 0.9 denser beyond 2 sigma (an under-counted one cannot be)
            denser = [no_peak_test(c, [j], [2], D)[0] for j in range(nb - 1) if j != 2]
            v3 = NOT if NOT in denser else (UNRESOLVED if all(v == UNRESOLVED for v in denser) else REPRODUCED)
            parts.append(combine([v1, v2, v3] if v1 == REPRODUCED else [v1, v2]))   # where the centre is denser
            rows.append(f"Ad {ad:g}: centre {pct(ex, z)} [{v1}], wall {pct(wex, wz)} [{v2}], 0.2-0.3 the densest "
                        f"within the noise [{v3}]")
        elif math.isclose(ad, 0.016):
            v, beyond, k = almost_uniform(c, 0, nb, D)
            parts.append(v)
            rows.append(f"Ad {ad:g}: largest departure {beyond:+.1f}σ beyond TOL_UNIFORM ({k} pooled sections) [{v}]")
        else:
            v1, wex, wz = peak_test(c, [nb - 1], range(0, nb - 1), D)
            v2, beyond, k = almost_uniform(c, 0, nb - 1, D)
            parts.append(combine([v1, v2]))
            rows.append(f"Ad {ad:g}: wall {pct(wex, wz)} [{v1}], inside 0.9 {beyond:+.1f}σ beyond TOL_UNIFORM [{v2}]")
    f.measured = "; ".join(rows)
    if not incomplete(f, missing, failed):
        f.verdict = combine(parts)
    return f


def particles_radial(ctx, t=100.0):
    runs, missing, failed = members(ctx, "nonadhesive", values=FIG5_ST, key="St_e")
    f = Finding("Ad = 0: C_r/C of the particles against St_e", "for every St_e a peak in the outermost section "
                "0.9 < r/R < 1; a uniform profile for low and for high St_e; at St_e = 6.4 the concentration "
                "increases towards the centre", "Figs. 5, 6", runs.values())
    sm, D = ctx["summaries"], ctx["noise"]["dispersion"]["C_particles"]
    rows, wall_pass = [], 0
    counts = {st: radial_counts(sm[n], "C_particles", t) for st, n in runs.items() if n in sm}
    for st, c in counts.items():
        f.details.append(f"St_e {st:g}: C_r/C {fmt_profile(c)}")
        v, ex, z = peak_test(c, [len(c) - 1], range(0, len(c) - 1), D)
        wall_pass += v == REPRODUCED
        rows.append(f"St_e {st:g} wall {pct(ex, z)}")
    uni = []
    for st in UNIFORM_ST:
        if st in counts:
            v, beyond, k = almost_uniform(counts[st], 0, len(counts[st]) - 1, D)
            uni.append(v)
            rows.append(f"St_e {st:g} inside 0.9: {beyond:+.1f}σ beyond TOL_UNIFORM [{v}]")
    centre = None
    if 6.4 in counts:
        centre, ex, z = peak_test(counts[6.4], range(0, 5), range(5, len(counts[6.4]) - 1), D)
        rows.append(f"St_e 6.4 r/R < 0.5 against 0.5-0.9: {pct(ex, z)} [{centre}]")
    f.measured = "; ".join(rows)
    f.test = (f"particle counts per section at t+ = {t:g}, dispersion D = {D:.2f}; the wall section denser than "
              f"the rest (2σ and TOL_UNIFORM) at Fig. 5's St_e (at most {allowed_failures(len(runs))} of "
              f"{len(runs)} not); almost uniform inside 0.9 at St_e {UNIFORM_ST[0]:g} and {UNIFORM_ST[1]:g}; "
              "r/R < 0.5 denser than 0.5-0.9 (2σ and TOL_UNIFORM) at 6.4")
    if not incomplete(f, missing, failed):
        f.verdict = combine([count_verdict(wall_pass, len(runs)), combine(uni), centre])
        f.details.append(f"wall peak at {wall_pass} of {len(runs)} St_e")
    return f


def st_agglomerates_radial(ctx, t=100.0):
    runs, missing, failed = members(ctx, "stokes", values=(0.8, 6.4, 25.6), key="St_e")
    f = Finding("St: radial agglomerate density", "at St_e = 0.8 agglomerates are uniformly distributed with a "
                "peak at the wall where particles deposit; at St_e = 6.4 a distinct increase towards the centre. "
                "At 25.6 §4 says the same as at 6.4, §3.8 (Fig. 13) the highest density near the wall after t+ 50: "
                "reported, not tested", "Figs. 11-13; §4", runs.values())
    sm, D = ctx["summaries"], ctx["noise"]["dispersion"]["C_agglomerates"]
    parts, rows = [], []
    for st, n in runs.items():
        if n not in sm:
            continue
        c = radial_counts(sm[n], "C_agglomerates", t)
        nb = len(c)
        f.details.append(f"St_e {st:g} ({n}): {c.sum():.0f} agglomerates; C_r/C by section: {fmt_profile(c)}")
        if math.isclose(st, 0.8):
            v1, ex, z = peak_test(c, [nb - 1], range(0, nb - 1), D)
            v2, beyond, k = almost_uniform(c, 0, nb - 1, D)
            parts.append(combine([v1, v2]))
            rows.append(f"St_e 0.8: wall {pct(ex, z)} [{v1}], inside 0.9 {beyond:+.1f}σ beyond TOL_UNIFORM [{v2}]")
        elif math.isclose(st, 6.4):
            v, ex, z = peak_test(c, range(0, 5), range(5, nb - 1), D)
            parts.append(v)
            rows.append(f"St_e 6.4: r/R < 0.5 against 0.5-0.9 {pct(ex, z)} [{v}]")
        else:
            ex, z = excess(c, range(0, 5), range(5, nb - 1), D)
            wex, wz = excess(c, [nb - 1], range(0, nb - 1), D)
            rows.append(f"St_e 25.6: r/R < 0.5 against 0.5-0.9 {pct(ex, z)}, wall {pct(wex, wz)}")
    f.measured = "; ".join(rows)
    f.test = (f"agglomerate counts per section at t+ = {t:g}, dispersion D = {D:.2f}; 0.8: the wall section denser "
              "than the rest (2σ and TOL_UNIFORM) and almost uniform inside 0.9; 6.4: r/R < 0.5 denser than "
              "0.5-0.9 (2σ and TOL_UNIFORM)")
    if not incomplete(f, missing, failed):
        f.verdict = combine(parts)
    return f


def mesh_check(ctx, times=(25.0, 50.0, 75.0, 100.0)):
    if not ctx["mesh"]:
        return None
    coarse, fine = ctx["mesh"]
    f = Finding("the mesh study at St_e = 0.4", "the medium and fine meshes agree on the mean size; the coarse "
                "differs at St_e = 0.4 (this checks the design: is the demo mesh to this scale what the paper's "
                "medium mesh is to its own?)", "Fig. 7", [coarse, fine])
    sm, nz = ctx["summaries"], ctx["noise"]
    if incomplete(f, [n for n in (coarse, fine) if n not in sm and n not in ctx["failed"]],
                  [n for n in (coarse, fine) if n in ctx["failed"]]):
        return f
    tol = diff_limit(nz, nz["mean_size_rel"])
    rel = {t: at(sm[fine], "mean_size", t) / at(sm[coarse], "mean_size", t) - 1.0 for t in times}
    mean_rel = float(np.mean(list(rel.values())))
    d = {k: at(sm[fine], k, times[-1]) - at(sm[coarse], k, times[-1])
         for k in ("fraction_in_agglomerates", "fraction_deposited")}
    f.measured = ("mean size, fine against demo: " + ", ".join(f"t+ {t:g}: {100 * r:+.1f} %" for t, r in rel.items()) +
                  f" (mean {100 * mean_rel:+.1f} %); at t+ {times[-1]:g} the fraction "
                  f"{d['fraction_in_agglomerates']:+.3f}, the deposited {d['fraction_deposited']:+.3f}")
    f.test = f"the mean relative difference within t·√2·σ = {100 * tol:.1f} %"
    f.verdict = AGREES if abs(mean_rel) <= tol else DIFFERS
    return f


FINDINGS = (st_mean_size_peak, st_fraction_plateau, lambda_invariance, st_agglomerates_radial, ad_fraction_range,
            ad_fraction_steady, ad_mean_size_steady, ad0_fraction, radial_regimes, particles_radial, mesh_check)


# --- the report ---------------------------------------------------------------------------------

def context(sweep, base, out, runs):
    """What the findings read: the summaries there are, the failed runs, the sweep's run entries
    and sets, and the noise."""
    spec = {s["name"]: s for s in runs}
    cfg = sweep.get("findings")
    if not cfg:
        raise FindingsError("the sweep has no 'findings' entry")
    sets = {k: (v["runs"] if isinstance(v, dict) else v) for k, v in sweep.get("figures", {}).items()}
    for need in ("stokes", "adhesion", "nonadhesive", "lambda"):
        if need not in sets:
            raise FindingsError(f"findings: the sweep has no figure set '{need}'")
    summaries, failed = {}, {}
    for n in spec:
        f = out / "summaries" / f"{n}.json"
        if f.exists():
            sm = json.loads(f.read_text())
            (failed if "failed" in sm else summaries)[n] = sm
    sc = cfg.get("scatter", {})
    sdir = (base / sc.get("summaries", "")).resolve()
    realisations = []
    for n in sc.get("runs", []):
        f = sdir / f"{n}.json"
        if not f.exists():
            raise FindingsError(f"findings: scatter run {n} has no summary at {f}")
        realisations.append(json.loads(f.read_text()))
    mesh = cfg.get("mesh")
    if mesh and (len(mesh) != 2 or any(m not in spec for m in mesh)):
        raise FindingsError(f"findings: mesh must name two runs of the sweep (got {mesh})")
    return {"summaries": summaries, "failed": failed, "spec": spec, "sets": sets, "noise": noise_of(realisations),
            "mesh": mesh}


def evaluate(ctx):
    """Every finding; one that cannot be computed says why in its verdict, the others go on."""
    out = []
    for fn in FINDINGS:
        try:
            f = fn(ctx)
        except Unresolved as err:
            f = Finding(fn.__name__, "", "", [], verdict=UNRESOLVED, details=[str(err)])
        except (ArithmeticError, KeyError, ValueError, TypeError, IndexError) as err:
            f = Finding(fn.__name__, "", "", [], verdict=ERROR, details=[f"{type(err).__name__}: {err}"])
        if f is not None:
            out.append(f)
    return out


def markdown(ctx, findings):
    nz = ctx["noise"]
    lines = [f"# The findings of {PAPER}, checked ({len(ctx['summaries'])} of {len(ctx['spec'])} runs finished)", "",
             "Written by `jkrflow.findings` from the summaries; its module's docstring states the tests. "
             f"σ, one run's scatter, from {len(nz['runs'])} realisations ({', '.join(nz['runs'])}) at t+ = "
             f"{nz['t_plus']:.3g}, {nz['df']} degrees of freedom: fraction in agglomerates "
             f"{nz['fraction_in_agglomerates']:.4f}, deposited {nz['fraction_deposited']:.4f}, mean size "
             f"{100 * nz['mean_size_rel']:.1f} % of its value; a difference of two runs is within the scatter "
             f"up to t·√2·σ = {diff_limit(nz, 1.0):.2f}σ. Radial counts: dispersion {nz['dispersion']['C_particles']:.2f} "
             f"(particles), {nz['dispersion']['C_agglomerates']:.2f} (agglomerates) times Poisson's.", "",
             "| finding | the paper's figure | measured here | verdict |", "|---|---|---|---|"]
    for f in findings:
        lines.append(f"| {f.key} | {f.figure} | {f.measured or '—'} | **{f.verdict}** |")
    lines.append("")
    for f in findings:
        lines += [f"## {f.key}", ""]
        if f.paper:
            lines.append(f"- The paper ({f.figure}): {f.paper}.")
        if f.runs:
            lines.append(f"- Runs: {', '.join(f.runs)}.")
        if f.measured:
            lines.append(f"- Measured: {f.measured}.")
        if f.test:
            lines.append(f"- Test: {f.test}.")
        lines += [f"- Verdict: **{f.verdict}**."] + [f"- {d}." for d in f.details] + [""]
    return "\n".join(lines)


def write(sweep, base, out, runs):
    """OUT/findings.md from what has finished; returns the findings."""
    ctx = context(sweep, base, out, runs)
    findings = evaluate(ctx)
    (out / "findings.md").write_text(markdown(ctx, findings))
    return findings


def main(argv=None):
    from jkrflow import sweep as sweep_mod
    ap = argparse.ArgumentParser(prog="python3 -m jkrflow.findings", description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep", type=pathlib.Path, help="the sweep's JSON file (with a 'findings' entry)")
    ap.add_argument("-o", "--out", type=pathlib.Path, required=True, help="the sweep's folder")
    a = ap.parse_args(argv)
    try:
        sw = json.loads(a.sweep.read_text())
        findings = write(sw, a.sweep.parent, a.out, sweep_mod.expand(sw))
    except (FindingsError, sweep_mod.SweepError, FileNotFoundError, json.JSONDecodeError) as err:
        print(f"jkrflow.findings: {err}", file=sys.stderr)
        return 2
    for f in findings:
        print(f"{f.verdict:36s} {f.key}")
    print(f"jkrflow findings: {a.out / 'findings.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
