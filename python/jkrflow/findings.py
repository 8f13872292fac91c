"""The findings of Haervig, Sorensen & Condra (2018) as checks on a reproduction sweep's summaries.

    /usr/bin/python3 -m jkrflow.findings SWEEP.json -o OUT

writes OUT/findings.md: for each finding the paper's words and figure, the runs it rests on, what
is measured here, the test, and a verdict: reproduced; reproduced where testable (the rest not
resolved or not reachable); partly (some parts reproduced, some not); not reproduced; not
reachable at this scale; not resolved (too few counts, or a value missing); not run yet; a run
failed; error. jkrflow.sweep writes the same file after every run when SWEEP.json has a
"findings" entry:

  "findings": {"scatter": {"summaries": DIR, "runs": [NAME, ...]},   (DIR relative to SWEEP.json)
               "mesh": [COARSE_RUN, FINE_RUN]}

The runs of each finding are the sweep's figure sets "stokes" (Ad = 0.05, lambda = 500, St_e
0.4-25.6: Table 2 rows 8-14), "adhesion" (St_e = 1, Ad = 0.001*2^x: rows 29-35), "nonadhesive"
(Ad = 0: rows 36-42) and "lambda" (lambda = 5000, Ad by eq. 24: rows 22-28); a run's St_e, Ad and
lambda are read from the sweep's entry.

The noise of the statistics. One run is one realisation: another placement of the particles or
another flow gives other numbers. The scatter runs are n realisations of one run; sigma is their
sample standard deviation at their last headline time, known to n - 1 degrees of freedom, so the
limits are Student's and the studentized range's at that df:
- the fraction in agglomerates v has sigma_v = sigma sqrt(v(1-v) / (v0(1-v0))), v0 the
  realisations' mean (binomial scaling); the mean size m has sigma_m = sigma_rel m sqrt(n0 / n),
  n the run's agglomerates and n0 the realisations' (fewer agglomerates, a noisier mean);
- two values differ where |difference| > t(0.975, n - 1) sqrt(sigma_a^2 + sigma_b^2); within one
  run (a change in time) the same limit, which is lenient (the two times are correlated);
- k runs are "almost constant" where their range is within the 95 % point of the range of k
  draws (scipy.stats.studentized_range at df = n - 1);
- a claim tested on k runs or pairs at 95 % each holds where no more of them fail than a true
  claim would fail with 95 % probability (binomial: none of one, one of 2-7, two of 8-9).

The noise of the radial profiles. Counts per section are recovered from C_r/C and the total.
Their scatter is Poisson's times a dispersion D: for agglomerates, the variance over the mean of
the section counts across the scatter runs; for the particles of a run at Ad = 0, the same across
its own records at t+ 50, 60, ..., 100 (a particle crosses the radius in about 10 t+; a profile
still drifting reads as more dispersed, so D is then an upper bound); at least 1. Profiles are
judged on contrasts: the density of some sections over that of others, minus 1, with its counting
sigma. A contrast is "up" where it exceeds TOL_UNIFORM by more than 2 sigma, "flat" where its size
is within TOL_UNIFORM + 2 sigma: the two exclude each other. A profile is "almost uniform" where
its centre contrast (the same sections as the finding's test of a centre peak) and, over the
whole radius, its wall contrast are flat and no pooled section departs from the mean density by more
than TOL_UNIFORM + 2 sigma. Sections are pooled from the centre until each expects MIN_EXPECTED
effective counts (counts / D); a contrast with fewer does not decide. The sections are the
summaries' r_edges (equal widths, as compute agglomerate makes them). The scatter was measured at
one point (its runs') and time; it is taken to hold at the others with the scalings above.

Time. At this scale a particle collides about TIME_FACTOR times less often than in the paper
(examples/pipe/REPRODUCTION.md, the design), so the paper's t+ corresponds here to about
TIME_FACTOR t+. A claim about a state after the paper's t+ = 80 cannot be tested in runs of 100
t+ when the quantity still moves the wrong way: such a part is "not reachable at this scale"; a
run already steady there, or moving in the claim's favour, is consistent with it.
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
TOL_UNIFORM = 0.25        # how far a density may depart from another and still be "almost uniform" (a reading)
MIN_EXPECTED = 5.0        # effective counts a (pooled) radial section needs
TOL_T = 0.5               # a record is "at" t+ when within this of it
TIME_FACTOR = 2.0         # the paper's t+ is here's TIME_FACTOR t+ (half the collision rate)
FIG5_ST = (0.8, 1.6, 3.2, 6.4, 12.8, 25.6)   # Fig. 5's panels (a)-(f)
UNIFORM_ST = (0.8, 25.6)                     # its lowest and highest St_e
OWN_D_TIMES = (50.0, 60.0, 70.0, 80.0, 90.0, 100.0)   # the records of a run's own dispersion

REPRODUCED, TESTABLE, PARTLY, NOT = "reproduced", "reproduced where testable", "partly", "not reproduced"
UNREACHABLE, UNRESOLVED = "not reachable at this scale", "not resolved"
NOT_RUN, FAILED, ERROR = "not run yet", "a run failed", "error"
AGREES, DIFFERS = "agrees (as the paper's medium mesh)", "differs (as the paper's coarse mesh)"


class FindingsError(RuntimeError):
    pass


class Unresolved(FindingsError):
    """A value a test needs is not in a summary (a record missing, a zero)."""


# --- reading the summaries ---------------------------------------------------------------------

def record(sm, t):
    """The index of the record nearest t+ = t (Unresolved if none is within TOL_T)."""
    tp = np.asarray(sm["stats"]["t_plus"])
    i = int(np.argmin(np.abs(tp - t)))
    if abs(tp[i] - t) > TOL_T:
        raise Unresolved(f"{sm['name']} has no record at t+ = {t:g}")
    return i


def at(sm, key, t):
    """The statistic `key` of a summary at the record nearest t+ = t."""
    return float(sm["stats"][key][record(sm, t)])


def mean_over(sm, key, t0, t1, step=5.0):
    return float(np.mean([at(sm, key, t) for t in np.arange(t0, t1 + 1e-9, step)]))


def edges_of(sm):
    """The radial sections' edges in r/R; they must be of equal width (compute agglomerate's)."""
    e = np.asarray(sm.get("r_edges") or [], dtype=float)
    if len(e) < 3 or not np.allclose(np.diff(e), e[1] - e[0]):
        raise Unresolved(f"{sm['name']}: its radial sections are missing or not of equal width")
    return e


def radial_counts(sm, which, t):
    """Counts per radial section at the record nearest t, from C_r/C and the total:
    compute agglomerate's C_k is section k's count over its area (2k + 1 for equal widths)
    normalised by the mean of the section densities (its default, norm sections), so n_k = N C_k
    (2k + 1) / sum_j C_j (2j + 1), N the particles (which = "C_particles") or the agglomerates of
    two or more ("C_agglomerates", deposited ones included) at that record."""
    i = record(sm, t)
    c = np.asarray(sm["radial"][which][i], dtype=float)
    if len(c) != len(edges_of(sm)) - 1:
        raise Unresolved(f"{sm['name']}: {which} has {len(c)} sections, r_edges {len(edges_of(sm)) - 1}")
    total = sm["stats"]["n_particles" if which == "C_particles" else "n_agglomerates"][i]
    w = c * (2.0 * np.arange(len(c)) + 1.0)
    return total * w / w.sum() if w.sum() > 0 else np.zeros_like(c)


def sections(sm, a, b):
    """The indices of the sections that lie within a <= r/R <= b."""
    e = edges_of(sm)
    return [k for k in range(len(e) - 1) if e[k] >= a - 1e-9 and e[k + 1] <= b + 1e-9]


def group(entry, key):
    """A group's value in a summary or a sweep's run entry, rounded so that equal values compare equal."""
    return round(float((entry["settings"] if "settings" in entry else entry)["groups"][key]), 9)


# --- the noise ------------------------------------------------------------------------------------

def dispersion(samples):
    """Variance over mean of counts per section across samples (rows), pooled over the sections
    that expect MIN_EXPECTED; at least 1."""
    c = np.asarray(samples, dtype=float)
    m = c.mean(axis=0)
    ok = m >= MIN_EXPECTED
    return max(1.0, float(np.mean(c.var(axis=0, ddof=1)[ok] / m[ok]))) if ok.any() and len(c) > 1 else 1.0


def noise_of(realisations):
    """sigma, its degrees of freedom, the values it was measured at and the agglomerates'
    radial dispersion, from realisations of one run."""
    n = len(realisations)
    if n < 2:
        raise FindingsError(f"the scatter needs two or more realisations (got {n})")
    t = min(sm["headline"][-1]["t_plus"] for sm in realisations)
    col = {k: np.array([at(sm, k, t) for sm in realisations])
           for k in ("fraction_in_agglomerates", "mean_size", "fraction_deposited", "n_agglomerates")}
    return {"fraction_in_agglomerates": float(np.std(col["fraction_in_agglomerates"], ddof=1)),
            "fraction_deposited": float(np.std(col["fraction_deposited"], ddof=1)),
            "mean_size_rel": float(np.std(col["mean_size"], ddof=1) / np.mean(col["mean_size"])),
            "fraction_mean": float(np.mean(col["fraction_in_agglomerates"])),
            "n_agglomerates_mean": float(np.mean(col["n_agglomerates"])),
            "df": n - 1, "D_agglomerates": dispersion([radial_counts(sm, "C_agglomerates", t) for sm in realisations]),
            "t_plus": t, "runs": [sm["name"] for sm in realisations]}


def sigma_fraction(nz, v):
    """One run's sigma of a fraction in agglomerates v (binomial scaling of the realisations')."""
    v, v0 = min(max(v, 0.01), 0.99), nz["fraction_mean"]
    return nz["fraction_in_agglomerates"] * math.sqrt(v * (1 - v) / (v0 * (1 - v0)))


def sigma_mean(nz, sm, t):
    """One run's sigma of its mean size at t (relative sigma scaled by its agglomerate count)."""
    m, n = at(sm, "mean_size", t), at(sm, "n_agglomerates", t)
    if n < 1 or m <= 0:
        raise Unresolved(f"{sm['name']} has no agglomerates at t+ = {t:g}")
    return nz["mean_size_rel"] * m * math.sqrt(nz["n_agglomerates_mean"] / n)


def diff_limit(nz, sigma_a, sigma_b=None):
    """The largest difference of two values (sigmas a and b) that is within the scatter."""
    sigma_b = sigma_a if sigma_b is None else sigma_b
    return float(sps.t.ppf(0.5 + P / 2, nz["df"])) * math.hypot(sigma_a, sigma_b)


def range_limit(nz, k, sigma):
    """The largest range of k values of one sigma that is within the scatter."""
    return float(sps.studentized_range.ppf(P, k, nz["df"])) * sigma if k > 1 else 0.0


def allowed_failures(k):
    """How many of k tests at level P a true claim fails with no more than 1 - P probability."""
    m = 0
    while sps.binom.sf(m, k, 1 - P) > 1 - P:
        m += 1
    return m


def trend(nz, sm, t0, t1):
    """+1, 0 or -1: the fraction in agglomerates rising, steady or falling from t0 to t1."""
    a, b = at(sm, "fraction_in_agglomerates", t0), at(sm, "fraction_in_agglomerates", t1)
    lim = diff_limit(nz, sigma_fraction(nz, b))
    return 1 if b - a > lim else (-1 if a - b > lim else 0)


# --- the radial tests ---------------------------------------------------------------------------

def density(counts):
    n = np.asarray(counts, dtype=float)
    d = n / (2.0 * np.arange(len(n)) + 1.0)
    return d / d.mean() if d.mean() > 0 else d


def fmt_profile(counts):
    return " ".join(f"{v:.2f}" for v in density(counts))


def contrast(counts, inner, outer, D):
    """The density of the sections `inner` over that of `outer`, minus 1, and its counting sigma
    (the ratio's, D times Poisson's on the counts); None when either side expects fewer than
    MIN_EXPECTED effective counts under one density."""
    n = np.asarray(counts, dtype=float)
    area = 2.0 * np.arange(len(n)) + 1.0
    inner, outer = list(inner), list(outer)
    ni, no = n[inner].sum(), n[outer].sum()
    ai, ao = area[inner].sum(), area[outer].sum()
    ei, eo = (ni + no) * ai / (ai + ao), (ni + no) * ao / (ai + ao)
    if ei / D < MIN_EXPECTED or eo / D < MIN_EXPECTED or no <= 0:
        return None
    ratio = (ni / ai) / (no / ao)
    return ratio - 1.0, ratio * math.sqrt(D * (1.0 / max(ni, 1.0) + 1.0 / no))


def up(c):
    """A contrast beyond TOL_UNIFORM by more than 2 sigma."""
    return UNRESOLVED if c is None else (REPRODUCED if c[0] - TOL_UNIFORM > 2.0 * c[1] else NOT)


def flat(c):
    """A contrast whose size is within TOL_UNIFORM + 2 sigma (the complement of up and of down)."""
    return UNRESOLVED if c is None else (REPRODUCED if abs(c[0]) <= TOL_UNIFORM + 2.0 * c[1] else NOT)


def not_up(c):
    """A contrast not beyond 2 sigma (no excess at all)."""
    return UNRESOLVED if c is None else (REPRODUCED if c[0] <= 2.0 * c[1] else NOT)


def fmt_c(c):
    return "too few" if c is None else f"{100 * c[0]:+.0f} % ± {100 * c[1]:.0f} %"


def pooled(counts, idx, D):
    """The sections idx pooled from the centre outwards until each expects MIN_EXPECTED effective
    counts under a uniform density: (observed, expected) arrays."""
    n = np.asarray(counts, dtype=float)[idx]
    area = 2.0 * np.asarray(idx, dtype=float) + 1.0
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


def almost_uniform(counts, idx, D, centre, wall=None):
    """(verdict, text): the sections idx almost uniform: their centre contrast (centre: the inner
    and the outer sections, those a test of a centre peak of the same finding uses, so that the
    two exclude each other) flat, every pooled section within TOL_UNIFORM + 2 sigma of their mean
    density, and, where `wall` (an index in idx) is given, the wall contrast (it against the rest)
    flat."""
    idx = list(idx)
    body = [k for k in idx if k != wall]
    c = contrast(counts, centre[0], centre[1], D)
    parts = [flat(c)]
    text = f"centre {fmt_c(c)}"
    if wall is not None:
        w = contrast(counts, [wall], body, D)
        parts.append(flat(w))
        text += f", wall {fmt_c(w)}"
    obs, exp = pooled(counts, idx, D)
    if len(obs) >= 2:
        beyond = (np.abs(obs / exp - 1.0) - TOL_UNIFORM) / np.sqrt(D / exp)
        parts.append(REPRODUCED if beyond.max() <= 2.0 else NOT)
        text += f", sections up to {beyond.max():+.1f}σ beyond the tolerance"
    else:
        parts.append(UNRESOLVED)
    v = NOT if NOT in parts else (REPRODUCED if all(p == REPRODUCED for p in parts) else UNRESOLVED)
    return v, text


def wall_on_uniform(counts, inside, wall, split, D):
    """(verdict, text): the wall sections denser than the rest ("up") on an almost uniform inside
    (Fig. 11's St_e = 0.8, Fig. 17's high Ad)."""
    w = contrast(counts, wall, inside, D)
    v1 = up(w)
    v2, text = almost_uniform(counts, inside, D, split)
    return combine([v1, v2]), f"wall {fmt_c(w)} [{v1}], inside 0.9 {text} [{v2}]"


# --- the findings -------------------------------------------------------------------------------

class Finding:
    def __init__(self, key, paper, figure, runs, measured="", test="", verdict=NOT_RUN, details=()):
        self.key, self.paper, self.figure, self.runs = key, paper, figure, list(runs)
        self.measured, self.test, self.verdict, self.details = measured, test, verdict, list(details)


def combine(parts):
    """One verdict from the verdicts of a finding's parts."""
    parts = [p for p in parts if p is not None]
    if not parts:
        return UNRESOLVED
    if all(p == REPRODUCED for p in parts):
        return REPRODUCED
    good = any(p in (REPRODUCED, TESTABLE, PARTLY) for p in parts)
    if good and (NOT in parts or PARTLY in parts):
        return PARTLY
    if good:
        return TESTABLE   # the rest not resolved or not reachable
    if NOT in parts:
        return NOT
    return UNREACHABLE if all(p == UNREACHABLE for p in parts) else UNRESOLVED


def count_verdict(passed, k):
    """k tests of one claim, `passed` of them passing."""
    if k == 0:
        return UNRESOLVED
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
    f.test = ("the largest at 6.4, or at 3.2 or 12.8 with 6.4 within the scatter of it, and 6.4 above both ends "
              "(0.4 and 25.6) by more than the scatter of a difference (t·σ_m, σ_m scaled by each run's "
              "agglomerate count)")
    if incomplete(f, missing, failed):
        return f
    sg = {st: sigma_mean(nz, sm[n], t) for st, n in runs.items()}
    peak_st = max(pts, key=pts.get)
    m64 = pts[6.4]
    near = peak_st == 6.4 or (peak_st in (3.2, 12.8) and pts[peak_st] - m64 <= diff_limit(nz, sg[peak_st], sg[6.4]))
    ends = (min(pts), max(pts))
    above = {e: m64 - pts[e] - diff_limit(nz, sg[6.4], sg[e]) for e in ends}
    f.verdict = REPRODUCED if near and all(v > 0 for v in above.values()) else NOT
    f.measured += (f"; the largest at St_e = {peak_st:g}; 6.4 above {ends[0]:g} by {m64 - pts[ends[0]]:+.2f} "
                   f"(limit {m64 - pts[ends[0]] - above[ends[0]]:.2f}) and above {ends[1]:g} by "
                   f"{m64 - pts[ends[1]]:+.2f} (limit {m64 - pts[ends[1]] - above[ends[1]]:.2f})")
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
    f.test = ("plateau: the range of the runs up to 6.4 within the studentized range of their σ_v; fall: 25.6 "
              "below 6.4 by more than the scatter of a difference, no step up beyond it")
    if incomplete(f, missing, failed):
        return f
    low = [v for st, v in pts.items() if st <= 6.4]
    high = [v for st, v in pts.items() if st >= 6.4]
    spread, limit = max(low) - min(low), range_limit(nz, len(low), sigma_fraction(nz, float(np.mean(low))))
    drop = high[0] - high[-1]
    lim = [diff_limit(nz, sigma_fraction(nz, a), sigma_fraction(nz, b)) for a, b in zip(high, high[1:])]
    plateau = REPRODUCED if spread <= limit else NOT
    falls = REPRODUCED if drop > diff_limit(nz, sigma_fraction(nz, high[0]), sigma_fraction(nz, high[-1])) and \
        all(b <= a + l for a, b, l in zip(high, high[1:], lim)) else NOT
    f.measured += (f"; range up to 6.4: {spread:.3f} (limit {limit:.3f}) [{plateau}]; from 6.4 to 25.6: "
                   f"{-drop:+.3f} [{falls}]")
    f.verdict = combine([plateau, falls])
    return f


def lambda_invariance(ctx, times=(25.0, 50.0, 75.0, 100.0)):
    soft, m1, f1 = members(ctx, "stokes", key="St_e")
    stiff, m2, f2 = members(ctx, "lambda", key="St_e")
    pairs = [(st, soft[st], stiff[st]) for st in stiff if st in soft]
    f = Finding("λ-invariance of the mean size", "λ = 500, Ad = 0.05 and λ = 5000, Ad = 0.05·10^(2/5) give almost "
                "the same mean size in time, for St_e 0.4-25.6", "Fig. 8", [n for _, a, b in pairs for n in (a, b)])
    sm, nz = ctx["summaries"], ctx["noise"]
    rows, passed = [], 0
    done = [(st, a, b) for st, a, b in pairs if a in sm and b in sm]
    for st, a, b in done:
        rel = float(np.mean([at(sm[b], "mean_size", t) / at(sm[a], "mean_size", t) - 1.0 for t in times]))
        tol = diff_limit(nz, sigma_mean(nz, sm[a], times[-1]) / at(sm[a], "mean_size", times[-1]),
                         sigma_mean(nz, sm[b], times[-1]) / at(sm[b], "mean_size", times[-1]))
        passed += abs(rel) <= tol
        rows.append(f"St_e {st:g}: {100 * rel:+.1f} % (limit {100 * tol:.1f} %)")
    if rows:
        f.measured = ("λ 5000 against λ 500, the relative difference of the mean size averaged over t+ " +
                      ", ".join(f"{t:g}" for t in times) + ": " + ", ".join(rows))
    f.test = (f"each within the scatter of a difference (relative σ_m at t+ {times[-1]:g}); at most "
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
    sm, nz = ctx["summaries"], ctx["noise"]
    late = {ad: mean_over(sm[n], "fraction_in_agglomerates", t0, t1) for ad, n in runs.items() if n in sm}
    if late:
        f.measured = f"mean over t+ {t0:g}-{t1:g}: " + ", ".join(f"{ad:g}: {v:.3f}" for ad, v in late.items())
    (ad_lo, n_lo), (ad_hi, n_hi) = list(runs.items())[0], list(runs.items())[-1]
    f.test = (f"below 0.03 at Ad = {ad_lo:g}, above 0.7 at Ad = {ad_hi:g}; a value on the wrong side that still "
              f"moves towards the bound (rising or falling by more than the scatter over t+ {t0:g}-{t1:g}), or on "
              f"the right side moving away from it, is not reachable at this scale (the paper's t+ {t0:g} is "
              f"here's {TIME_FACTOR * t0:g})")
    if incomplete(f, missing, failed):
        return f
    parts = []
    for ad, n, bound, below in ((ad_lo, n_lo, 0.03, True), (ad_hi, n_hi, 0.7, False)):
        v, tr = late[ad], trend(nz, sm[n], t0, t1)
        toward = tr > 0 if below else tr < 0   # the way that leaves the claim's side
        holds = v < bound if below else v > bound
        if holds:
            parts.append(UNREACHABLE if toward else REPRODUCED)
        else:
            parts.append(UNREACHABLE if (tr < 0 if below else tr > 0) else NOT)
        f.details.append(f"Ad = {ad:g}: {v:.4f}, {['falling', 'steady', 'rising'][tr + 1]} [{parts[-1]}]")
    f.verdict = combine(parts)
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
        s = sigma_fraction(nz, b) if stat.startswith("fraction") else sigma_mean(nz, sm[n], t1)
        ok = abs(b - a) <= diff_limit(nz, s)
        passed += ok
        rows.append(f"{ad:g}: {a:.3f} → {b:.3f} ({b - a:+.3f}{'' if ok else ', changing'})")
    if rows:
        f.measured = f"t+ {t0:g} → {t1:g}: " + ", ".join(rows)
    f.test = (f"each change within the scatter of a difference (lenient within one run), at most "
              f"{allowed_failures(len(runs))} of {len(runs)} outside; a set still changing is not reachable at "
              f"this scale: the paper's t+ {t0:g} is here's {TIME_FACTOR * t0:g}, beyond the runs")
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
                "few agglomerates in resolved collisions: below 0.003", "§3.9", runs.values())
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
    sm, D = ctx["summaries"], ctx["noise"]["D_agglomerates"]
    f.test = (f"agglomerate counts per section at t+ = {t:g}, D = {D:.2f}, TOL_UNIFORM = {TOL_UNIFORM}. Ad 0.002: "
              "r/R < 0.4 against 0.4-0.9 up, the wall section against the rest with no excess beyond 2σ, and "
              "0.2-0.3 not below r/R < 0.2 nor below any other section inside 0.9 beyond 2σ; Ad 0.016: almost "
              "uniform over the whole radius; Ad 0.064: the wall against the rest up, almost uniform inside 0.9")
    parts, rows = [], []
    for ad, n in runs.items():
        if n not in sm:
            continue
        s = sm[n]
        c = radial_counts(s, "C_agglomerates", t)
        inside, wall = sections(s, 0.0, 0.9), sections(s, 0.9, 1.0)
        split = (sections(s, 0.0, 0.4), sections(s, 0.4, 0.9))   # the centre regime's contrast
        f.details.append(f"Ad = {ad:g} ({n}): {c.sum():.0f} agglomerates; C_r/C by section: {fmt_profile(c)}")
        if math.isclose(ad, 0.002):
            cen = contrast(c, *split, D)
            wal = contrast(c, wall, inside, D)
            v1, v2 = up(cen), not_up(wal)
            sec2 = sections(s, 0.2, 0.3)
            rivals = [contrast(c, sections(s, 0.0, 0.2), sec2, D)] + \
                [contrast(c, [j], sec2, D) for j in inside if j not in sec2 and j not in sections(s, 0.0, 0.2)]
            # the maximum at 0.2-0.3: decided only where it can be told from the very centre
            v3 = UNRESOLVED if rivals[0] is None else (NOT if NOT in [not_up(r) for r in rivals] else REPRODUCED)
            parts.append(combine([v1, v2, v3]) if v1 == REPRODUCED else combine([v1, v2]))
            rows.append(f"Ad {ad:g}: centre {fmt_c(cen)} [{v1}], wall {fmt_c(wal)} [{v2}], 0.2-0.3 against r/R < 0.2 "
                        f"{fmt_c(rivals[0])} and the rest [{v3}]")
        elif math.isclose(ad, 0.016):
            v, text = almost_uniform(c, inside + wall, D, split, wall=wall[0])
            parts.append(v)
            rows.append(f"Ad {ad:g}: {text} [{v}]")
        else:
            v, text = wall_on_uniform(c, inside, wall, split, D)
            parts.append(v)
            rows.append(f"Ad {ad:g}: {text}")
    f.measured = "; ".join(rows)
    if not incomplete(f, missing, failed):
        f.verdict = combine(parts)
    return f


def own_dispersion(sm):
    """A run's particle dispersion from its own records at OWN_D_TIMES."""
    return dispersion([radial_counts(sm, "C_particles", t) for t in OWN_D_TIMES])


def particles_radial(ctx, t=100.0):
    runs, missing, failed = members(ctx, "nonadhesive", values=FIG5_ST, key="St_e")
    f = Finding("Ad = 0: C_r/C of the particles against St_e", "for every St_e a peak in the outermost section "
                "0.9 < r/R < 1; a uniform profile for low and for high St_e; at St_e = 6.4 the concentration "
                "increases towards the centre", "Figs. 5, 6", runs.values())
    sm = ctx["summaries"]
    rows, wall_pass, uni, centre = [], 0, [], None
    for st, n in runs.items():
        if n not in sm:
            continue
        s = sm[n]
        c, D = radial_counts(s, "C_particles", t), own_dispersion(s)
        inside, wall = sections(s, 0.0, 0.9), sections(s, 0.9, 1.0)
        split = (sections(s, 0.0, 0.5), sections(s, 0.5, 0.9))   # the centre test's contrast at 6.4
        f.details.append(f"St_e {st:g}: D = {D:.2f}, C_r/C {fmt_profile(c)}")
        w = contrast(c, wall, inside, D)
        wall_pass += up(w) == REPRODUCED
        rows.append(f"St_e {st:g} wall {fmt_c(w)}")
        if any(math.isclose(st, u) for u in UNIFORM_ST):
            v, text = almost_uniform(c, inside, D, split)
            uni.append(v)
            rows.append(f"St_e {st:g} inside 0.9: {text} [{v}]")
        if math.isclose(st, 6.4):
            cen = contrast(c, *split, D)
            centre = up(cen)
            rows.append(f"St_e 6.4 r/R < 0.5 against 0.5-0.9: {fmt_c(cen)} [{centre}]")
    f.measured = "; ".join(rows)
    f.test = (f"particle counts per section at t+ = {t:g}, D each run's own, TOL_UNIFORM = {TOL_UNIFORM}: the wall "
              f"against the rest up at Fig. 5's St_e (at most {allowed_failures(len(runs))} of {len(runs)} not); "
              f"almost uniform inside 0.9 at St_e {UNIFORM_ST[0]:g} and {UNIFORM_ST[1]:g}; r/R < 0.5 against "
              "0.5-0.9 up at 6.4")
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
    sm, D = ctx["summaries"], ctx["noise"]["D_agglomerates"]
    f.test = (f"agglomerate counts per section at t+ = {t:g}, D = {D:.2f}, TOL_UNIFORM = {TOL_UNIFORM}; 0.8: the "
              "wall against the rest up and almost uniform inside 0.9; 6.4: r/R < 0.5 against 0.5-0.9 up")
    parts, rows = [], []
    for st, n in runs.items():
        if n not in sm:
            continue
        s = sm[n]
        c = radial_counts(s, "C_agglomerates", t)
        inside, wall = sections(s, 0.0, 0.9), sections(s, 0.9, 1.0)
        split = (sections(s, 0.0, 0.5), sections(s, 0.5, 0.9))
        cen = contrast(c, *split, D)
        wal = contrast(c, wall, inside, D)
        f.details.append(f"St_e {st:g} ({n}): {c.sum():.0f} agglomerates; C_r/C by section: {fmt_profile(c)}")
        if math.isclose(st, 0.8):
            v, text = wall_on_uniform(c, inside, wall, split, D)
            parts.append(v)
            rows.append(f"St_e 0.8: {text}")
        elif math.isclose(st, 6.4):
            parts.append(up(cen))
            rows.append(f"St_e 6.4: r/R < 0.5 against 0.5-0.9 {fmt_c(cen)} [{parts[-1]}]")
        else:
            rows.append(f"St_e {st:g}: r/R < 0.5 against 0.5-0.9 {fmt_c(cen)}, wall {fmt_c(wal)}")
    f.measured = "; ".join(rows)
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
    t1 = times[-1]
    tol = diff_limit(nz, sigma_mean(nz, sm[coarse], t1) / at(sm[coarse], "mean_size", t1),
                     sigma_mean(nz, sm[fine], t1) / at(sm[fine], "mean_size", t1))
    rel = {t: at(sm[fine], "mean_size", t) / at(sm[coarse], "mean_size", t) - 1.0 for t in times}
    mean_rel = float(np.mean(list(rel.values())))
    d = {k: at(sm[fine], k, t1) - at(sm[coarse], k, t1) for k in ("fraction_in_agglomerates", "fraction_deposited")}
    f.measured = ("mean size, fine against demo: " + ", ".join(f"t+ {t:g}: {100 * r:+.1f} %" for t, r in rel.items()) +
                  f" (mean {100 * mean_rel:+.1f} %); at t+ {t1:g} the fraction "
                  f"{d['fraction_in_agglomerates']:+.3f}, the deposited {d['fraction_deposited']:+.3f}")
    f.test = f"the mean relative difference within the scatter of a difference ({100 * tol:.1f} %)"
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
             f"{100 * nz['mean_size_rel']:.1f} % of its value (at a fraction of {nz['fraction_mean']:.3f} and "
             f"{nz['n_agglomerates_mean']:.0f} agglomerates; scaled to other runs as the docstring says); a "
             f"difference of two runs of one σ is within the scatter up to t·√2·σ = {diff_limit(nz, 1.0):.2f}σ. "
             f"Radial counts: the agglomerates' dispersion {nz['D_agglomerates']:.2f} times Poisson's, the "
             "particles' each run's own.", "",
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
