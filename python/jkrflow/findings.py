"""The findings of Haervig, Sorensen & Condra (2018) as checks on a reproduction sweep's summaries.

    /usr/bin/python3 -m jkrflow.findings SWEEP.json -o OUT

writes OUT/findings.md: for each finding the paper's words and figure, the runs it rests on, what
is measured here, the test, and a verdict: reproduced, partly, not reproduced, not resolved (too
few agglomerates or particles in a radial section for the test to decide), or not run yet.
jkrflow.sweep writes the same file after every run when SWEEP.json has a "findings" entry:

  "findings": {"scatter": {"summaries": DIR, "runs": [NAME, ...]},   (DIR relative to SWEEP.json)
               "mesh": [COARSE_RUN, FINE_RUN]}

The runs of each finding are the sweep's figure sets "stokes" (Ad = 0.05, lambda = 500, St_e
0.4-25.6: Table 2 rows 8-14), "adhesion" (St_e = 1, Ad = 0.001*2^x: rows 29-35), "nonadhesive"
(Ad = 0: rows 36-42) and "lambda" (lambda = 5000, Ad by eq. 24: rows 22-28); a run's St_e, Ad and
lambda are read from its summary.

The noise. One realisation of a run has a scatter: another placement of the particles or another
flow gives other numbers. sigma is the sample standard deviation of the scatter runs (several
realisations of one run, at their last headline time): absolute for the fractions, relative to
the mean for the mean size. Two runs differ where |difference| > 2*sqrt(2)*sigma (two standard
deviations of a difference of two runs); a set of k runs is "almost constant" where its range is
within the 95 % quantile of the range of k draws of one normal distribution (the studentized
range, scipy.stats.studentized_range, infinite degrees of freedom). Radial sections carry
counting (Poisson) noise instead: a section's count n has sigma = sqrt(n), a profile is uniform
where chi^2 against the uniform one is within its 95 % quantile (sections pooled from the centre
until each expects 5 or more), and a test on sections with fewer than 5 expected counts does not
decide.
"""
import argparse
import json
import math
import pathlib
import sys

import numpy as np
from scipy import stats as sps

PAPER = "Haervig, Sorensen & Condra (2018)"
WITHIN = 2.0 * math.sqrt(2.0)   # a difference of two runs, in one run's sigma
P = 0.95                         # the quantile of the range and chi^2 tests
MIN_EXPECTED = 5.0               # counts a radial test needs per (pooled) section
UNIFORM_ST = (0.8, 25.6)         # Fig. 5's lowest and highest St_e (its panels a and f)
TOL_T = 0.5                      # a record is "at" t+ when within this of it

REPRODUCED, PARTLY, NOT, UNRESOLVED, NOT_RUN = ("reproduced", "partly", "not reproduced", "not resolved",
                                                "not run yet")


class FindingsError(RuntimeError):
    pass


# --- reading the summaries ---------------------------------------------------------------------

def at(sm, key, t):
    """The statistic `key` of a summary at the record nearest t+ = t, or None if none is within TOL_T."""
    tp = np.asarray(sm["stats"]["t_plus"])
    i = int(np.argmin(np.abs(tp - t)))
    return float(sm["stats"][key][i]) if abs(tp[i] - t) <= TOL_T else None


def radial_counts(sm, which, t):
    """Counts per radial section at the record nearest t (None if none is near), from C_r/C and the
    total: compute agglomerate's C_k is section k's count over its area (2k + 1) normalised by the
    mean of the section densities, so n_k = N C_k (2k + 1) / sum_j C_j (2j + 1), N the particles
    (which = "C_particles") or the agglomerates ("C_agglomerates") at that record."""
    tp = np.asarray(sm["stats"]["t_plus"])
    i = int(np.argmin(np.abs(tp - t)))
    if abs(tp[i] - t) > TOL_T:
        return None
    c = np.asarray(sm["radial"][which][i], dtype=float)
    total = sm["stats"]["n_particles" if which == "C_particles" else "n_agglomerates"][i]
    w = c * (2.0 * np.arange(len(c)) + 1.0)
    return total * w / w.sum() if w.sum() > 0 else np.zeros_like(c)


def group(sm, key):
    """A group's value in a summary or in a sweep's run entry."""
    return float((sm["settings"] if "settings" in sm else sm)["groups"][key])


def scatter_sigma(summaries):
    """One run's sigma from realisations of it: {fraction_in_agglomerates, fraction_deposited}
    absolute, mean_size relative; their last common headline time and names."""
    if len(summaries) < 2:
        raise FindingsError(f"the scatter needs two or more realisations (got {len(summaries)})")
    t = min(sm["headline"][-1]["t_plus"] for sm in summaries)
    h = [{k: at(sm, k, t) for k in ("fraction_in_agglomerates", "mean_size", "fraction_deposited")} for sm in summaries]
    col = {k: np.array([x[k] for x in h]) for k in h[0]}
    return {"fraction_in_agglomerates": float(np.std(col["fraction_in_agglomerates"], ddof=1)),
            "fraction_deposited": float(np.std(col["fraction_deposited"], ddof=1)),
            "mean_size_rel": float(np.std(col["mean_size"], ddof=1) / np.mean(col["mean_size"])),
            "t_plus": t, "runs": [sm["name"] for sm in summaries]}


def range_limit(k):
    """The 95 % quantile of the range of k normal draws, in their sigma."""
    return float(sps.studentized_range.ppf(P, k, np.inf)) if k > 1 else 0.0


# --- the radial tests ---------------------------------------------------------------------------

def pooled(counts, lo=0, hi=None):
    """Sections lo..hi-1 with their expected share under a uniform density (area, 2k + 1), pooled
    from the centre outwards until each expects MIN_EXPECTED: (observed, expected) arrays."""
    hi = len(counts) if hi is None else hi
    n = np.asarray(counts[lo:hi], dtype=float)
    area = 2.0 * np.arange(lo, hi) + 1.0
    e = n.sum() * area / area.sum()
    obs, exp, o_acc, e_acc = [], [], 0.0, 0.0
    for o_k, e_k in zip(n, e):
        o_acc, e_acc = o_acc + o_k, e_acc + e_k
        if e_acc >= MIN_EXPECTED:
            obs.append(o_acc)
            exp.append(e_acc)
            o_acc = e_acc = 0.0
    if e_acc > 0 and exp:   # the outermost remainder joins the last pooled section
        obs[-1] += o_acc
        exp[-1] += e_acc
    return np.array(obs), np.array(exp)


def uniform_test(counts, lo=0, hi=None):
    """(uniform?, chi2, limit, pooled sections), or (None, ...) when too few counts to decide."""
    obs, exp = pooled(counts, lo, hi)
    if len(obs) < 2:
        return None, float("nan"), float("nan"), len(obs)
    chi2 = float(((obs - exp) ** 2 / exp).sum())
    limit = float(sps.chi2.ppf(P, len(obs) - 1))
    return chi2 <= limit, chi2, limit, len(obs)


def excess(counts, inner, outer):
    """The density of sections `inner` over that of `outer` (ranges of section indices), minus 1,
    and that excess in its counting sigma; None when either expects < MIN_EXPECTED."""
    n = np.asarray(counts, dtype=float)
    area = 2.0 * np.arange(len(n)) + 1.0
    ni, no = n[list(inner)].sum(), n[list(outer)].sum()
    ai, ao = area[list(inner)].sum(), area[list(outer)].sum()
    tot = ni + no
    if tot * ai / (ai + ao) < MIN_EXPECTED or tot * ao / (ai + ao) < MIN_EXPECTED:
        return None, None
    ratio = (ni / ai) / (no / ao) if no > 0 else float("inf")
    # sigma of the ratio of two Poisson densities, from the counts expected under equal density
    ei, eo = tot * ai / (ai + ao), tot * ao / (ai + ao)
    sigma = math.sqrt(1.0 / ei + 1.0 / eo)
    return ratio - 1.0, (ratio - 1.0) / sigma


def density(counts):
    n = np.asarray(counts, dtype=float)
    d = n / (2.0 * np.arange(len(n)) + 1.0)
    return d / d.mean() if d.mean() > 0 else d


def fmt_profile(counts):
    return " ".join(f"{v:.2f}" for v in density(counts))


# --- the findings -------------------------------------------------------------------------------

class Finding:
    def __init__(self, key, paper, figure, runs, measured, test, verdict, details=()):
        self.key, self.paper, self.figure, self.runs = key, paper, figure, runs
        self.measured, self.test, self.verdict, self.details = measured, test, verdict, list(details)


def _missing(names, summaries):
    return [n for n in names if n not in summaries]


def _combine(parts):
    """One verdict from sub-verdicts: every one reproduced, some, or none."""
    decided = [p for p in parts if p in (REPRODUCED, NOT)]
    if not decided:
        return UNRESOLVED
    if all(p == REPRODUCED for p in parts):
        return REPRODUCED
    return PARTLY if REPRODUCED in decided else (NOT if len(decided) == len(parts) else UNRESOLVED)


def by_value(names, summaries, key):
    return sorted(((group(summaries[n], key), n) for n in names), key=lambda x: x[0])


def st_mean_size_peak(ctx, t=100.0):
    names = ctx["sets"]["stokes"]
    key, figure = "St: peak of the mean size", "Figs. 7, 9; §4"
    paper = ("the mean number of particles per agglomerate is highest at an intermediate St_e ≈ 6.4 "
             "(St_e 0.4-25.6, Ad = 0.05)")
    sm = ctx["summaries"]
    have = [n for n in names if n in sm]
    if not have:
        return Finding(key, paper, figure, names, "", "", NOT_RUN, ["no run finished"])
    pts = [(st, at(sm[n], "mean_size", t)) for st, n in by_value(have, sm, "St_e")]
    peak_st, peak = max(pts, key=lambda x: x[1])
    m64 = dict(pts).get(6.4)
    tol = WITHIN * ctx["sigma"]["mean_size_rel"] * peak
    if peak_st == 6.4:
        verdict, how = REPRODUCED, "the largest mean size is at St_e = 6.4"
    elif m64 is not None and peak - m64 <= tol and peak_st in (3.2, 12.8):
        verdict, how = REPRODUCED, f"the largest is at St_e = {peak_st:g}, St_e = 6.4 within the scatter of it"
    else:
        verdict, how = NOT, f"the largest is at St_e = {peak_st:g}"
    missing = _missing(names, sm)
    if missing:
        verdict, how = NOT_RUN, f"so far the largest is at St_e = {peak_st:g}"
    measured = f"at t+ = {t:g}: " + ", ".join(f"{st:g}: {m:.2f}" for st, m in pts) + f"; {how}"
    test = (f"the peak at 6.4, or at 3.2 or 12.8 with 6.4 within 2√2σ = {tol:.2f} of it "
            f"(σ {100 * ctx['sigma']['mean_size_rel']:.1f} % of the mean size)")
    half = [(st, at(sm[n], "mean_size", t / 2)) for st, n in by_value(have, sm, "St_e")]
    details = [f"at t+ = {t / 2:g} (half the collisions: the paper's time at this scale, see the design): " +
               ", ".join(f"{st:g}: {m:.2f}" for st, m in half) + f"; largest at St_e = {max(half, key=lambda x: x[1])[0]:g}"]
    return Finding(key, paper, figure, names, measured, test, verdict,
                   details + ([f"missing: {', '.join(missing)}"] if missing else []))


def st_fraction_plateau(ctx, t=100.0):
    names = ctx["sets"]["stokes"]
    paper = ("the fraction of particles in agglomerates at t+ = 100 is almost independent of St_e up to "
             "St_e ≈ 6.4; above it, higher St_e gives a lower fraction")
    key = "St: fraction in agglomerates against St_e"
    sm = ctx["summaries"]
    missing = _missing(names, sm)
    if missing:
        have = [n for n in names if n in sm]
        pts = [(st, at(sm[n], "fraction_in_agglomerates", t)) for st, n in by_value(have, sm, "St_e")]
        return Finding(key, paper, "Fig. 10; §4", names, f"at t+ = {t:g}: " + ", ".join(f"{st:g}: {f:.3f}" for st, f in pts)
                       if pts else "", "", NOT_RUN, [f"missing: {', '.join(missing)}"])
    pts = [(st, at(sm[n], "fraction_in_agglomerates", t)) for st, n in by_value(names, sm, "St_e")]
    low = [f for st, f in pts if st <= 6.4]
    high = [f for st, f in pts if st >= 6.4]
    s = ctx["sigma"]["fraction_in_agglomerates"]
    spread, limit = max(low) - min(low), range_limit(len(low)) * s
    drop = high[0] - high[-1]
    steps_down = all(b <= a + WITHIN * s for a, b in zip(high, high[1:]))
    plateau = REPRODUCED if spread <= limit else NOT
    falls = REPRODUCED if drop > WITHIN * s and steps_down else NOT
    measured = (f"at t+ = {t:g}: " + ", ".join(f"{st:g}: {f:.3f}" for st, f in pts) +
                f"; range up to 6.4: {spread:.3f}; from 6.4 to 25.6: {-drop:+.3f}")
    test = (f"plateau: the range of the {len(low)} runs up to 6.4 within {limit:.3f} (the 95 % range of "
            f"{len(low)} draws, σ = {s:.4f}) [{plateau}]; fall: 6.4 to 25.6 lower by more than 2√2σ = "
            f"{WITHIN * s:.3f}, no step up beyond it [{falls}]")
    return Finding(key, paper, "Fig. 10; §4", names, measured, test, _combine([plateau, falls]))


def ad_fraction_range(ctx, t0=80.0, t1=100.0):
    names = ctx["sets"]["adhesion"]
    paper = "after t+ ≈ 80 the fraction in agglomerates runs from below 0.03 (Ad = 0.001) to above 0.7 (Ad = 0.064)"
    key = "Ad: range of the fraction in agglomerates"
    sm = ctx["summaries"]
    ads = by_value(names, ctx["spec"], "Ad")
    (ad_lo, n_lo), (ad_hi, n_hi) = ads[0], ads[-1]

    def late(n):   # the mean over t+ t0..t1, in steps of 5
        return float(np.mean([at(sm[n], "fraction_in_agglomerates", t) for t in np.arange(t0, t1 + 1e-9, 5.0)]))

    parts, texts = [], []
    for ad, n, ok, bound in ((ad_lo, n_lo, lambda f: f < 0.03, "< 0.03"), (ad_hi, n_hi, lambda f: f > 0.7, "> 0.7")):
        if n in sm:
            f = late(n)
            parts.append(REPRODUCED if ok(f) else NOT)
            texts.append(f"Ad = {ad:g}: {f:.4f} ({bound}: {parts[-1]})")
        else:
            parts.append(NOT_RUN)
            texts.append(f"Ad = {ad:g}: not run yet")
    between = ", ".join(f"{ad:g}: {late(n):.3f}" for ad, n in ads if n in sm)
    verdict = NOT_RUN if NOT_RUN in parts else _combine(parts)
    return Finding(key, paper, "Fig. 15; §4", names,
                   (f"mean over t+ {t0:g}-{t1:g}: {between}; " if between else "") + "; ".join(texts),
                   "the paper's two bounds, at the two ends of the Ad series", verdict,
                   [f"missing: {', '.join(_missing(names, sm))}"] if _missing(names, sm) else [])


def _steady(ctx, key, stat, paper, figure, t0, tol_of):
    names = ctx["sets"]["adhesion"]
    sm = ctx["summaries"]
    have = [n for n in names if n in sm]
    if not have:
        return Finding(key, paper, figure, names, "", "", NOT_RUN, ["no run finished"])
    rows, parts = [], []
    for ad, n in by_value(have, sm, "Ad"):
        a, b = at(sm[n], stat, t0), at(sm[n], stat, 100.0)
        tol = tol_of(b)
        parts.append(REPRODUCED if abs(b - a) <= tol else NOT)
        rows.append(f"{ad:g}: {a:.3f} → {b:.3f} ({b - a:+.3f})")
    measured = f"t+ {t0:g} → 100: " + ", ".join(rows)
    test = "each change within 2√2σ, the difference of two runs " + ("(σ of the fraction)" if stat.startswith("fraction")
                                                                     else "(σ relative to the mean size)")
    n_ok = parts.count(REPRODUCED)
    verdict = REPRODUCED if n_ok == len(parts) else (PARTLY if n_ok else NOT)
    missing = _missing(names, sm)
    return Finding(key, paper, figure, names, measured, test, NOT_RUN if missing else verdict,
                   [f"{n_ok} of {len(parts)} runs steady"] + ([f"missing: {', '.join(missing)}"] if missing else []))


def ad_fraction_steady(ctx):
    s = ctx["sigma"]["fraction_in_agglomerates"]
    return _steady(ctx, "Ad: fraction steady after t+ ≈ 80", "fraction_in_agglomerates",
                   "the fraction in agglomerates is independent of time after t+ ≈ 80, for every Ad", "Fig. 15",
                   80.0, lambda v: WITHIN * s)


def ad_mean_size_steady(ctx):
    s = ctx["sigma"]["mean_size_rel"]
    return _steady(ctx, "Ad: mean size steady after t+ ≈ 90", "mean_size",
                   "the mean number of particles per agglomerate is constant in time after t+ ≈ 90, for every Ad",
                   "Fig. 16", 90.0, lambda v: WITHIN * s * v)


def ad0_fraction(ctx):
    names = ctx["sets"]["nonadhesive"]
    sm = ctx["summaries"]
    key = "Ad = 0: fraction in agglomerates below 0.003"
    paper = "non-adhesive particles (Ad = 0) still form a few agglomerates in resolved collisions: below 0.003"
    have = [n for n in names if n in sm]
    if not have:
        return Finding(key, paper, "§3.5", names, "", "", NOT_RUN, ["no run finished"])
    worst = [(group(sm[n], "St_e"), max(sm[n]["stats"]["fraction_in_agglomerates"])) for n in have]
    worst.sort()
    ok = all(f < 0.003 for _, f in worst)
    verdict = (REPRODUCED if ok else NOT) if len(have) == len(names) else (NOT if not ok else NOT_RUN)
    measured = "largest over each run: " + ", ".join(f"St_e {st:g}: {f:.4f}" for st, f in worst)
    return Finding(key, paper, "§3.5", names, measured, "every run below 0.003 at every record", verdict,
                   [f"missing: {', '.join(_missing(names, sm))}"] if _missing(names, sm) else [])


def radial_regimes(ctx, t=100.0):
    """Fig. 17: agglomerates at the centre (peak at 0.2 < r/R < 0.3, no wall peak) for almost non-
    adhesive particles, uniform at intermediate Ad, uniform with a wall peak at high Ad."""
    names = ctx["sets"]["adhesion"]
    sm = ctx["summaries"]
    key = "Ad: three radial regimes of the agglomerates"
    paper = ("agglomerates collect towards the centre with a maximum at 0.2 < r/R < 0.3 and no wall peak at "
             "Ad = 0.002; almost uniform at Ad = 0.016; almost uniform with an accumulation at the wall "
             "(deposits) at high Ad")
    want = {0.002: "centre", 0.016: "uniform", 0.064: "wall"}
    by_ad = {group(ctx["spec"][n], "Ad"): n for n in names}
    parts, rows, details = [], [], []
    for ad, regime in want.items():
        n = by_ad.get(ad)
        if n is None or n not in sm:
            parts.append(NOT_RUN)
            rows.append(f"Ad = {ad:g}: not run yet")
            continue
        c = radial_counts(sm[n], "C_agglomerates", t)
        nb = len(c)
        details.append(f"Ad = {ad:g} ({n}): {c.sum():.0f} agglomerates; C_r/C by section: {fmt_profile(c)}")
        if regime == "centre":
            ex, z = excess(c, range(0, 4), range(4, nb - 1))
            wall_ex, wall_z = excess(c, [nb - 1], range(0, nb - 1))
            if ex is None or wall_ex is None:
                parts.append(UNRESOLVED)
                rows.append(f"Ad = {ad:g}: {c.sum():.0f} agglomerates, too few to test")
                continue
            peak = int(np.argmax(density(c)))
            ok = z > 2.0 and wall_z < 2.0
            parts.append(REPRODUCED if ok else NOT)
            rows.append(f"Ad = {ad:g}: r/R < 0.4 {100 * ex:+.0f} % ({z:+.1f}σ) against 0.4-0.9, wall section "
                        f"{100 * wall_ex:+.0f} % ({wall_z:+.1f}σ); densest {peak / nb:.1f}-{(peak + 1) / nb:.1f}")
        elif regime == "uniform":
            ok, chi2, limit, k = uniform_test(c)
            if ok is None:
                parts.append(UNRESOLVED)
                rows.append(f"Ad = {ad:g}: too few agglomerates to test")
                continue
            parts.append(REPRODUCED if ok else NOT)
            rows.append(f"Ad = {ad:g}: χ² {chi2:.1f} against the 95 % limit {limit:.1f} ({k} pooled sections)")
        else:
            wall_ex, wall_z = excess(c, [nb - 1], range(0, nb - 1))
            ok_u, chi2, limit, k = uniform_test(c, 0, nb - 1)
            if wall_ex is None or ok_u is None:
                parts.append(UNRESOLVED)
                rows.append(f"Ad = {ad:g}: too few agglomerates to test")
                continue
            ok = wall_z > 2.0 and ok_u
            parts.append(REPRODUCED if ok else NOT)
            rows.append(f"Ad = {ad:g}: wall section {100 * wall_ex:+.0f} % ({wall_z:+.1f}σ), inside it χ² {chi2:.1f} "
                        f"against {limit:.1f}")
    verdict = NOT_RUN if NOT_RUN in parts else _combine(parts)
    test = ("counts per section from C_r/C and the agglomerate count at t+ = 100; centre: sections r/R < 0.4 "
            "denser than 0.4-0.9 by over 2σ and the wall section not by 2σ; uniform: χ² within 95 %; wall: "
            "the wall section denser than the rest by over 2σ, the rest uniform")
    return Finding(key, paper, "Fig. 17; §4", [by_ad[a] for a in want if a in by_ad], "; ".join(rows), test,
                   verdict, details)


def lambda_invariance(ctx, times=(25.0, 50.0, 75.0, 100.0)):
    sm = ctx["summaries"]
    key = "λ-invariance of the mean size"
    paper = ("λ = 500, Ad = 0.05 and λ = 5000, Ad = 0.05·10^(2/5) give almost the same mean size in time, "
             "for St_e 0.4-25.6")
    soft = {group(ctx["spec"][n], "St_e"): n for n in ctx["sets"]["stokes"]}
    stiff = {group(ctx["spec"][n], "St_e"): n for n in ctx["sets"]["lambda"]}
    pairs = [(st, soft[st], stiff[st]) for st in sorted(stiff) if st in soft]
    names = [n for _, a, b in pairs for n in (a, b)]
    done = [(st, a, b) for st, a, b in pairs if a in sm and b in sm]
    if not done:
        return Finding(key, paper, "Fig. 8", names, "", "", NOT_RUN, ["no pair finished"])
    s = ctx["sigma"]["mean_size_rel"]
    rows, parts = [], []
    for st, a, b in done:
        rel = [(at(sm[b], "mean_size", t) - at(sm[a], "mean_size", t)) / at(sm[a], "mean_size", t) for t in times]
        worst = max(rel, key=abs)
        parts.append(REPRODUCED if abs(worst) <= WITHIN * s else NOT)
        rows.append(f"St_e {st:g}: {100 * worst:+.1f} %")
    n_ok = parts.count(REPRODUCED)
    if len(done) < len(pairs):
        verdict = NOT if n_ok < len(parts) else NOT_RUN
    else:
        verdict = REPRODUCED if n_ok == len(parts) else (PARTLY if n_ok else NOT)
    measured = "largest relative difference (λ 5000 − λ 500) over t+ " + ", ".join(f"{t:g}" for t in times) + ": " + \
        ", ".join(rows)
    return Finding(key, paper, "Fig. 8", names, measured,
                   f"each within 2√2σ = {100 * WITHIN * s:.1f} % (σ relative to the mean size)", verdict,
                   [f"{n_ok} of {len(done)} St_e within; {len(pairs) - len(done)} pairs not run yet"])


def particles_radial(ctx, t=100.0):
    """Fig. 5: non-adhesive particles' C_r/C against St_e."""
    names = ctx["sets"]["nonadhesive"]
    sm = ctx["summaries"]
    key = "Ad = 0: C_r/C of the particles against St_e"
    paper = ("for every St_e a peak in the outermost section 0.9 < r/R < 1; a uniform profile for low and for "
             "high St_e; at St_e = 6.4 the concentration increases towards the centre")
    by_st = {group(ctx["spec"][n], "St_e"): n for n in names}
    have = {st: n for st, n in by_st.items() if n in sm}
    if not have:
        return Finding(key, paper, "Figs. 5, 6", names, "", "", NOT_RUN, ["no run finished"])
    counts = {st: radial_counts(sm[n], "C_particles", t) for st, n in sorted(have.items())}
    details = [f"St_e {st:g}: C_r/C {fmt_profile(c)}" for st, c in counts.items()]
    wall_parts, rows = [], []
    for st, c in counts.items():
        nb = len(c)
        ex, z = excess(c, [nb - 1], range(0, nb - 1))
        wall_parts.append(UNRESOLVED if ex is None else (REPRODUCED if z > 2.0 else NOT))
        rows.append(f"St_e {st:g} wall section {100 * ex:+.0f} % ({z:+.1f}σ)" if ex is not None else f"St_e {st:g}: few")
    uni_parts = []
    for st in UNIFORM_ST:
        if st in counts:
            ok, chi2, limit, k = uniform_test(counts[st], 0, len(counts[st]) - 1)
            uni_parts.append(UNRESOLVED if ok is None else (REPRODUCED if ok else NOT))
            rows.append(f"St_e {st:g} inside 0.9: χ² {chi2:.1f} against {limit:.1f}")
        else:
            uni_parts.append(NOT_RUN)
    centre = NOT_RUN
    if 6.4 in counts:
        c = counts[6.4]
        ex, z = excess(c, range(0, 5), range(5, len(c) - 1))
        centre = UNRESOLVED if ex is None else (REPRODUCED if z > 2.0 else NOT)
        if ex is not None:
            rows.append(f"St_e 6.4 r/R < 0.5 against 0.5-0.9: {100 * ex:+.0f} % ({z:+.1f}σ)")
    parts = [_combine(wall_parts) if len(have) == len(by_st) else NOT_RUN, _combine(uni_parts)
             if NOT_RUN not in uni_parts else NOT_RUN, centre]
    verdict = NOT_RUN if NOT_RUN in parts else _combine(parts)
    test = ("counts per section at t+ = 100; wall peak: the outermost section denser than the rest by over 2σ "
            f"[{parts[0]}]; uniform at the lowest and highest St_e: χ² inside r/R < 0.9 within 95 % [{parts[1]}]; "
            f"centre at 6.4: r/R < 0.5 denser than 0.5-0.9 by over 2σ [{parts[2]}]")
    return Finding(key, paper, "Figs. 5, 6", names, "; ".join(rows), test, verdict, details)


def mesh_check(ctx, times=(25.0, 50.0, 75.0, 100.0)):
    sm = ctx["summaries"]
    pair = ctx["mesh"]
    key = "the mesh study at St_e = 0.4"
    paper = "the medium and fine meshes agree on the mean size; the coarse differs at St_e = 0.4"
    if not pair:
        return None
    coarse, fine = pair
    if coarse not in sm or fine not in sm:
        return Finding(key, paper, "Fig. 7", list(pair), "", "", NOT_RUN, [])
    s = ctx["sigma"]["mean_size_rel"]
    rel = [(t, (at(sm[fine], "mean_size", t) - at(sm[coarse], "mean_size", t)) / at(sm[coarse], "mean_size", t))
           for t in times]
    d = {k: at(sm[fine], k, 100.0) - at(sm[coarse], k, 100.0) for k in ("fraction_in_agglomerates", "fraction_deposited")}
    agree = all(abs(r) <= WITHIN * s for _, r in rel)
    measured = ("mean size, fine against coarse: " + ", ".join(f"t+ {t:g}: {100 * r:+.1f} %" for t, r in rel) +
                f"; at t+ 100 the fraction {d['fraction_in_agglomerates']:+.3f}, the deposited {d['fraction_deposited']:+.3f}")
    return Finding(key, paper, "Fig. 7", list(pair), measured,
                   f"each within 2√2σ = {100 * WITHIN * s:.1f} %: agree, the mesh is to this scale what the paper's "
                   "medium mesh is to its own; else it is its coarse one", REPRODUCED if agree else NOT)


FINDINGS = (st_mean_size_peak, st_fraction_plateau, lambda_invariance, ad_fraction_range, ad_fraction_steady,
            ad_mean_size_steady, ad0_fraction, radial_regimes, particles_radial, mesh_check)


# --- the report ---------------------------------------------------------------------------------

def context(sweep, base, out, runs):
    """What the findings read: the summaries there are, the sweep's run specs, its sets, sigma."""
    spec = {s["name"]: s for s in runs}
    cfg = sweep.get("findings")
    if not cfg:
        raise FindingsError("the sweep has no 'findings' entry")
    sets = {k: (v["runs"] if isinstance(v, dict) else v) for k, v in sweep.get("figures", {}).items()}
    for need in ("stokes", "adhesion", "nonadhesive", "lambda"):
        if need not in sets:
            raise FindingsError(f"findings: the sweep has no figure set '{need}'")
    summaries = {}
    for n in spec:
        f = out / "summaries" / f"{n}.json"
        if f.exists():
            sm = json.loads(f.read_text())
            if "failed" not in sm:
                summaries[n] = sm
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
    return {"summaries": summaries, "spec": spec, "sets": sets, "sigma": scatter_sigma(realisations), "mesh": mesh}


def evaluate(ctx):
    return [f for f in (fn(ctx) for fn in FINDINGS) if f is not None]


def markdown(ctx, findings):
    sg = ctx["sigma"]
    done = len(ctx["summaries"])
    lines = [f"# The findings of {PAPER}, checked ({done} of {len(ctx['spec'])} runs finished)", "",
             "Written by `jkrflow.findings` from the summaries; the tests are its module's docstring. "
             f"σ, one run's scatter, from {len(sg['runs'])} realisations ({', '.join(sg['runs'])}) at t+ = "
             f"{sg['t_plus']:.3g}: fraction in agglomerates {sg['fraction_in_agglomerates']:.4f}, deposited "
             f"{sg['fraction_deposited']:.4f}, mean size {100 * sg['mean_size_rel']:.1f} % of its value.", "",
             "| finding | the paper's figure | measured here | verdict |", "|---|---|---|---|"]
    for f in findings:
        lines.append(f"| {f.key} | {f.figure} | {f.measured or '—'} | **{f.verdict}** |")
    lines.append("")
    for f in findings:
        lines += [f"## {f.key}", "", f"- The paper ({f.figure}): {f.paper}.", f"- Runs: {', '.join(f.runs)}."]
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
        print(f"{f.verdict:15s} {f.key}")
    print(f"jkrflow findings: {a.out / 'findings.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
