"""jkrflow.findings: each finding's verdict on made-up summaries built to hold or to break it, the
counts behind C_r/C (on a committed run), the noise of the knob realisations, the radial tests'
false-alarm rates, the verdicts of missing, failed and broken runs, and the command line."""
import json
import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from jkrflow import findings as fd

REPO = pathlib.Path(__file__).resolve().parents[2]
ST = [0.4, 0.8, 1.6, 3.2, 6.4, 12.8, 25.6]
AD = [0.001, 0.002, 0.004, 0.008, 0.016, 0.032, 0.064]
T = np.arange(0.0, 100.0 + 1e-9, 0.5)
# sigma as the knob realisations give it, 4 degrees of freedom: a difference of two runs is within
# the scatter up to t(0.975, 4) sqrt(2) sigma = 3.93 sigma (0.049 in the fraction, 11.8 % in the mean size)
# (measured at a fraction of 0.5 and 100 agglomerates: the made-up runs below scale by about 1)
NOISE = {"fraction_in_agglomerates": 0.0125, "fraction_deposited": 0.005, "mean_size_rel": 0.03, "df": 4,
         "fraction_mean": 0.5, "n_agglomerates_mean": 100.0, "D_agglomerates": 1.0, "t_plus": 25.0,
         "runs": ["a", "b"]}
EDGES = np.linspace(0.0, 1.0, 11).tolist()


def c_of_counts(counts):
    """C_r/C as compute agglomerate writes it (lammps-plugin/models/agglomerate_stats.h,
    normalised_density with norm sections), restated: count over area 2k+1, over the mean density."""
    d = np.asarray(counts, float) / (2 * np.arange(len(counts)) + 1)
    return d / d.mean()


def summary(name, St_e=1.0, Ad=0.05, lam=500.0, fraction=lambda t: 0.5 + 0 * t, mean=lambda t: 3.0 + 0 * t,
            particles=None, agglomerates=None, n_p=3000, particles_at=None):
    """A summary of the sweep's form: series of t+ and radial counts (10 sections) at every record;
    particles_at(t): the particle counts of the record at t (default: `particles` at every one)."""
    particles = np.full(10, n_p / 10.0) if particles is None else np.asarray(particles, float)
    agglomerates = np.full(10, 10.0) if agglomerates is None else np.asarray(agglomerates, float)
    p_rec = [np.asarray(particles_at(t), float) if particles_at else particles for t in T]
    return {"name": name, "settings": {"groups": {"St_e": St_e, "Ad": Ad, "lam": lam}},
            "stats": {"t_plus": T.tolist(), "fraction_in_agglomerates": fraction(T).tolist(),
                      "mean_size": mean(T).tolist(), "fraction_deposited": (0.3 + 0 * T).tolist(),
                      "n_particles": [p.sum() for p in p_rec], "n_agglomerates": [agglomerates.sum()] * len(T)},
            "radial": {"C_particles": [c_of_counts(p).tolist() for p in p_rec],
                       "C_agglomerates": [c_of_counts(agglomerates).tolist()] * len(T)},
            "r_edges": EDGES, "headline": [{"t_plus": 100.0}]}


def spec(name, St_e, Ad, lam):
    return {"name": name, "groups": {"St_e": St_e, "Ad": Ad, "lam": lam}}


SETS = {"stokes": [f"stokes_St{s:g}" for s in ST], "adhesion": [f"adhesion_Ad{a:g}" for a in AD],
        "nonadhesive": [f"ad0_St{s:g}" for s in ST], "lambda": [f"lambda5000_St{s:g}" for s in ST]}
SPEC = {**{f"stokes_St{s:g}": spec(f"stokes_St{s:g}", s, 0.05, 500.0) for s in ST},
        **{f"adhesion_Ad{a:g}": spec(f"adhesion_Ad{a:g}", 1.0, a, 500.0) for a in AD},
        **{f"ad0_St{s:g}": spec(f"ad0_St{s:g}", s, 0.0, 500.0) for s in ST},
        **{f"lambda5000_St{s:g}": spec(f"lambda5000_St{s:g}", s, 0.1256, 5000.0) for s in ST},
        "mesh_fine": spec("mesh_fine", 0.4, 0.05, 500.0)}


def ctx(summaries, mesh=None, failed=()):
    return {"summaries": summaries, "failed": {n: {} for n in failed}, "spec": SPEC, "sets": SETS,
            "noise": NOISE, "mesh": mesh}


def stokes(mean_of_st, fraction_of_st=lambda st: 0.6):
    return {f"stokes_St{s:g}": summary(f"stokes_St{s:g}", St_e=s, mean=lambda t, s=s: mean_of_st(s) + 0 * t,
                                       fraction=lambda t, s=s: fraction_of_st(s) + 0 * t) for s in ST}


def profile(n, density):
    area = 2 * np.arange(10) + 1.0
    w = area * np.asarray(density, float)
    return np.rint(n * w / w.sum())


def test_counts_of_a_committed_run_are_whole_and_add_up():
    """On the sweep's first run the counts recovered from C_r/C are whole numbers (to 1e-6) that add
    up to the particles and the agglomerates at every record: the reconstruction matches how the
    plugin normalises."""
    sm = json.loads((REPO / "examples/pipe/reproduction/summaries/stokes_St0.4.json").read_text())
    for t in (25.0, 50.0, 100.0):
        for which, total in (("C_particles", "n_particles"), ("C_agglomerates", "n_agglomerates")):
            c = fd.radial_counts(sm, which, t)
            assert np.abs(c - np.rint(c)).max() < 1e-6
            assert c.sum() == pytest.approx(fd.at(sm, total, t))
    with pytest.raises(fd.Unresolved, match="no record at t\\+ = 150"):
        fd.radial_counts(sm, "C_agglomerates", 150.0)


def test_noise_of_the_knobs_realisations():
    """sigma from the committed knob realisations, against their t+ = 25 values as
    examples/pipe/knobs/table.md prints them (4 digits)."""
    names = ["reference", "seed2019", "seed2020", "flow2019", "reference_again"]
    sms = [json.loads((REPO / "examples/pipe/knobs/summaries" / f"{n}.json").read_text()) for n in names]
    nz = fd.noise_of(sms)
    assert nz["t_plus"] == pytest.approx(25.0, abs=0.01) and nz["df"] == 4
    assert nz["fraction_in_agglomerates"] == pytest.approx(np.std([0.5667, 0.5357, 0.5457, 0.5500, 0.5620], ddof=1),
                                                           abs=1e-4)
    sizes = [2.787, 2.622, 2.611, 2.705, 2.676]
    assert nz["mean_size_rel"] == pytest.approx(np.std(sizes, ddof=1) / np.mean(sizes), abs=2e-4)
    assert nz["fraction_mean"] == pytest.approx(np.mean([0.5667, 0.5357, 0.5457, 0.5500, 0.5620]), abs=1e-4)
    assert nz["D_agglomerates"] >= 1.0
    with pytest.raises(fd.FindingsError, match="two or more"):
        fd.noise_of(sms[:1])


def test_limits():
    # t(0.975, 4) = 2.776 and the 95 % point of the range of 5 normal draws at df = 4: 6.29
    # (tables of Student's t and of the studentized range)
    assert fd.diff_limit(NOISE, 1.0) == pytest.approx(2.776 * math.sqrt(2), abs=0.002)
    assert fd.range_limit(NOISE, 5, 1.0) == pytest.approx(6.29, abs=0.01)
    assert [fd.allowed_failures(k) for k in (1, 2, 7, 8)] == [0, 1, 1, 2]


def test_combine():
    R, P, N, U, X, W = fd.REPRODUCED, fd.PARTLY, fd.NOT, fd.UNRESOLVED, fd.UNREACHABLE, fd.TESTABLE
    for parts, want in (([R, R], R), ([R, N], P), ([P, N, N], P), ([P, P, P], P), ([P, U, N], P), ([N, U], N),
                        ([N, N], N), ([X, X], X), ([U, X], U), ([R, U], W), ([R, X], W), ([W, N], P), ([W, R], W),
                        ([], U)):
        assert fd.combine(parts) == want, parts


def test_radial_contrasts():
    rng = np.random.default_rng(1)
    area = (2 * np.arange(10) + 1) / 100.0
    inner, outer = range(0, 5), range(5, 9)

    def draws(centre, n=3000, k=1000):
        p = area * np.where(np.arange(10) < 5, centre, 1.0)
        return [rng.multinomial(n, p / p.sum()) for _ in range(k)]
    # a centre exactly TOL_UNIFORM denser is "flat" in at least 97.7 % of draws and "up" in almost none
    at_tol = [fd.contrast(d, inner, outer, 1.0) for d in draws(1.0 + fd.TOL_UNIFORM)]
    assert np.mean([fd.flat(c) == fd.REPRODUCED for c in at_tol]) > 0.975
    assert np.mean([fd.up(c) == fd.REPRODUCED for c in at_tol]) < 0.025
    # up and flat exclude each other on every draw
    assert all((fd.up(c) == fd.REPRODUCED) != (fd.flat(c) == fd.REPRODUCED) or fd.up(c) == fd.NOT
               for c in at_tol)
    # a centre 1.6 times as dense (about TOL + 6 sigma at 3 000 counts) is "up" in nearly every draw
    assert np.mean([fd.up(fd.contrast(d, inner, outer, 1.0)) == fd.REPRODUCED for d in draws(1.6, k=200)]) > 0.97
    # a uniform profile is almost uniform, a centre twice as dense is not
    split = (range(0, 5), range(5, 9))
    assert fd.almost_uniform(profile(3000, [1.0] * 10), range(9), 1.0, split)[0] == fd.REPRODUCED
    assert fd.almost_uniform(profile(3000, [2.0] * 5 + [1.0] * 5), range(9), 1.0, split)[0] == fd.NOT
    # too few counts do not decide
    assert fd.contrast(np.array([0, 0, 0, 1, 0, 1, 0, 1, 0, 1]), inner, outer, 1.0) is None
    assert fd.almost_uniform(np.array([0, 0, 0, 1, 0, 1, 0, 1, 0, 1]), range(10), 1.0, split)[0] == fd.UNRESOLVED


def test_own_dispersion():
    """A run's particle dispersion from its own records: about 1 for independent (Poisson) counts,
    about 2 when the particles come in pairs."""
    rng = np.random.default_rng(2)
    area = (2 * np.arange(10) + 1) / 100.0
    singles = summary("s", particles_at=lambda t: rng.multinomial(3000, area))
    pairs = summary("p", particles_at=lambda t: 2 * rng.multinomial(1500, area))
    assert 0.5 < fd.own_dispersion(singles) < 1.7   # floored at 1
    assert 1.3 < fd.own_dispersion(pairs) < 3.2


def test_mean_size_peak():
    at64 = fd.st_mean_size_peak(ctx(stokes(lambda s: 5.0 - abs(math.log2(s / 6.4)) * 0.4)))
    assert at64.verdict == fd.REPRODUCED
    low = fd.st_mean_size_peak(ctx(stokes(lambda s: 5.0 - math.log2(s / 0.4) * 0.3)))
    assert low.verdict == fd.NOT and "largest at St_e = 0.4" in low.measured
    # the peak at 3.2, 6.4 within 11.8 % of 5.0 (0.59) of it and well above the ends: reproduced; 0.7 below: not
    assert fd.st_mean_size_peak(ctx(stokes(lambda s: {3.2: 5.0, 6.4: 4.6}.get(s, 3.0)))).verdict == fd.REPRODUCED
    assert fd.st_mean_size_peak(ctx(stokes(lambda s: {3.2: 5.0, 6.4: 4.3}.get(s, 3.0)))).verdict == fd.NOT
    # a flat series whose largest is at 6.4 by a hair has no peak
    assert fd.st_mean_size_peak(ctx(stokes(lambda s: 3.0 + 0.01 * (s == 6.4)))).verdict == fd.NOT
    some = stokes(lambda s: 3.0)
    del some["stokes_St25.6"]
    f = fd.st_mean_size_peak(ctx(some))
    assert f.verdict == fd.NOT_RUN and "stokes_St25.6" in " ".join(f.details)
    assert fd.st_mean_size_peak(ctx(some, failed=["stokes_St25.6"])).verdict == fd.FAILED


def test_fraction_plateau_then_fall():
    plateau = lambda s: 0.60 + 0.01 * (s == 1.6) if s <= 6.4 else 0.60 - 0.15 * math.log2(s / 6.4)
    assert fd.st_fraction_plateau(ctx(stokes(lambda s: 3.0, plateau))).verdict == fd.REPRODUCED
    # rising by 0.1 up to 6.4: beyond the range limit 6.29 sigma = 0.079, while the fall holds: partly
    rising = lambda s: 0.5 + 0.1 * math.log2(s / 0.4) / 4 if s <= 6.4 else 0.6 - 0.15 * math.log2(s / 6.4)
    assert fd.st_fraction_plateau(ctx(stokes(lambda s: 3.0, rising))).verdict == fd.PARTLY
    assert fd.st_fraction_plateau(ctx(stokes(lambda s: 3.0, lambda s: 0.6))).verdict == fd.PARTLY
    up = lambda s: 0.5 + 0.05 * math.log2(s / 0.4)
    assert fd.st_fraction_plateau(ctx(stokes(lambda s: 3.0, up))).verdict == fd.NOT


def adhesion(fraction_of, mean_of=lambda ad, t: 3.0 + 0 * t, radial=None):
    return {f"adhesion_Ad{a:g}": summary(f"adhesion_Ad{a:g}", Ad=a, fraction=lambda t, a=a: fraction_of(a, t),
                                         mean=lambda t, a=a: mean_of(a, t),
                                         agglomerates=(radial or {}).get(a)) for a in AD}


def test_ad_range_and_steady_state():
    good = adhesion(lambda a, t: 0.02 + (0.72 - 0.02) * math.log2(a / 0.001) / 6 + 0 * t)
    assert fd.ad_fraction_range(ctx(good)).verdict == fd.REPRODUCED
    assert fd.ad_fraction_steady(ctx(good)).verdict == fd.REPRODUCED
    assert fd.ad_mean_size_steady(ctx(good)).verdict == fd.REPRODUCED
    assert fd.ad_fraction_range(ctx(adhesion(lambda a, t: 0.05 + 0.7 * math.log2(a / 0.001) / 6 + 0 * t))).verdict \
        == fd.PARTLY
    # short of 0.7 at the top and still rising: not reachable at this scale (with the bottom below 0.03: partly)
    short = adhesion(lambda a, t: 0.02 + 0.5 * (a / 0.064) * t / 100)
    f = fd.ad_fraction_range(ctx(short))
    assert f.verdict == fd.TESTABLE and fd.UNREACHABLE in " ".join(f.details)
    # at the bottom: below 0.03 but rising fast is not reachable either; above it and steady is not reproduced
    climbing = adhesion(lambda a, t: 0.005 + 0.00115 * np.clip(t - 80, 0, None) if a == 0.001 else 0.75 + 0 * t)
    assert fd.ad_fraction_range(ctx(climbing)).verdict == fd.TESTABLE
    # short and falling: not reproduced
    falling = adhesion(lambda a, t: 0.02 + (a / 0.064) * (0.6 - 0.001 * t))
    assert fd.NOT in " ".join(fd.ad_fraction_range(ctx(falling)).details)
    # still rising after t+ 80 by 0.1 per 20 t+ in every run: not reachable
    rising = adhesion(lambda a, t: 0.3 + 0.005 * t)
    assert fd.ad_fraction_steady(ctx(rising)).verdict == fd.UNREACHABLE
    # a jump of a third at t+ 95 in one run is one failure of seven: steady; in three runs: not
    one = adhesion(lambda a, t: 0.3 + 0 * t, mean_of=lambda a, t: 3.0 + 1.0 * (t > 95) * (a > 0.05))
    assert fd.ad_mean_size_steady(ctx(one)).verdict == fd.REPRODUCED
    three = adhesion(lambda a, t: 0.3 + 0 * t, mean_of=lambda a, t: 3.0 + 1.0 * (t > 95) * (a > 0.01))
    f = fd.ad_mean_size_steady(ctx(three))
    assert f.verdict == fd.UNREACHABLE and "4 of 7" in f.details[0]


def test_ad0_below_three_per_mille():
    runs = {f"ad0_St{s:g}": summary(f"ad0_St{s:g}", St_e=s, Ad=0.0, fraction=lambda t: 0.002 + 0 * t) for s in ST}
    assert fd.ad0_fraction(ctx(runs)).verdict == fd.REPRODUCED
    # 0.004 of 3 000 is 6 pairs, sigma 0.0012: within two sigma of 0.003, undecided
    runs["ad0_St3.2"] = summary("ad0_St3.2", St_e=3.2, Ad=0.0, fraction=lambda t: 0.004 + 0 * t)
    assert fd.ad0_fraction(ctx(runs)).verdict == fd.UNRESOLVED
    runs["ad0_St3.2"] = summary("ad0_St3.2", St_e=3.2, Ad=0.0, fraction=lambda t: 0.01 + 0 * t)
    assert fd.ad0_fraction(ctx(runs)).verdict == fd.NOT
    assert fd.ad0_fraction(ctx({"ad0_St0.4": runs["ad0_St0.4"]})).verdict == fd.NOT_RUN


def test_radial_regimes():
    centre = profile(600, [2.5, 2.6, 2.8, 2.6, 1.3, 1.0, 0.9, 0.9, 0.9, 0.9])
    uniform = profile(600, [1.0] * 10)
    wall = profile(600, [1.0] * 9 + [3.0])
    runs = adhesion(lambda a, t: 0.3 + 0 * t, radial={0.002: centre, 0.016: uniform, 0.064: wall})
    f = fd.radial_regimes(ctx(runs))
    assert f.verdict == fd.REPRODUCED, f.measured
    swapped = adhesion(lambda a, t: 0.3 + 0 * t, radial={0.002: wall, 0.016: centre, 0.064: centre})
    assert fd.radial_regimes(ctx(swapped)).verdict == fd.NOT
    # the centre regime with its maximum at the very centre instead of 0.2-0.3: that part fails
    inner = profile(600, [6.0, 2.6, 1.8, 1.6, 1.3, 1.0, 0.9, 0.9, 0.9, 0.9])
    f = fd.radial_regimes(ctx(adhesion(lambda a, t: 0.3 + 0 * t, radial={0.002: inner, 0.016: uniform, 0.064: wall})))
    assert f.verdict == fd.PARTLY and "and the rest [not reproduced]" in f.measured
    few = adhesion(lambda a, t: 0.3 + 0 * t, radial={0.002: profile(8, [1.0] * 10), 0.016: uniform, 0.064: wall})
    assert fd.radial_regimes(ctx(few)).verdict == fd.TESTABLE
    # one profile for the intermediate and the high Ad (the wall 1.6 times as dense) cannot pass both
    same = profile(400, [1.0] * 9 + [1.6])
    both = adhesion(lambda a, t: 0.3 + 0 * t, radial={0.002: centre, 0.016: same, 0.064: same})
    assert fd.radial_regimes(ctx(both)).verdict == fd.PARTLY
    assert fd.radial_regimes(ctx({k: v for k, v in runs.items() if "0.064" not in k})).verdict == fd.NOT_RUN


def test_particles_radial_fig5():
    def runs(profiles):
        return {f"ad0_St{s:g}": summary(f"ad0_St{s:g}", St_e=s, Ad=0.0, particles=profiles(s)) for s in ST}
    paper = lambda s: profile(3000, ([1.8, 1.7, 1.6, 1.5, 1.4, 0.9, 0.8, 0.8, 0.8, 2.0] if s == 6.4
                                     else [1.0] * 9 + [2.0]))
    assert fd.particles_radial(ctx(runs(paper))).verdict == fd.REPRODUCED
    # St_e = 0.4 is not one of Fig. 5's panels: its profile does not count
    odd = lambda s: profile(3000, [1.0] * 10) if s == 0.4 else paper(s)
    assert fd.particles_radial(ctx(runs(odd))).verdict == fd.REPRODUCED
    no_wall = lambda s: profile(3000, [1.0] * 10)   # uniform, but no wall peak and no centre at 6.4
    assert fd.particles_radial(ctx(runs(no_wall))).verdict == fd.PARTLY
    outwards = lambda s: profile(3000, [0.4, 0.5, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 1.0])
    assert fd.particles_radial(ctx(runs(outwards))).verdict == fd.NOT
    # one profile at every St_e (centre 1.3-1.4 times the outer part, wall twice) cannot be both uniform and centred
    for centre in (1.3, 1.35, 1.4):
        same = lambda s: profile(3000, [centre] * 5 + [1.0] * 4 + [2.0])
        assert fd.particles_radial(ctx(runs(same))).verdict == fd.PARTLY


def test_agglomerates_against_st():
    def runs(profiles):
        return {f"stokes_St{s:g}": summary(f"stokes_St{s:g}", St_e=s, agglomerates=profiles(s)) for s in ST}
    paper = lambda s: profile(400, [2.0] * 5 + [1.0] * 4 + [1.5] if s == 6.4 else [1.0] * 9 + [3.0])
    assert fd.st_agglomerates_radial(ctx(runs(paper))).verdict == fd.REPRODUCED
    flat_64 = lambda s: profile(400, [1.0] * 9 + [3.0])
    assert fd.st_agglomerates_radial(ctx(runs(flat_64))).verdict == fd.PARTLY
    outwards = lambda s: profile(400, [0.4, 0.5, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 1.0])
    assert fd.st_agglomerates_radial(ctx(runs(outwards))).verdict == fd.NOT


def test_lambda_invariance_and_mesh():
    soft = stokes(lambda s: 3.0)
    same = {f"lambda5000_St{s:g}": summary(f"lambda5000_St{s:g}", St_e=s, lam=5000.0, mean=lambda t: 3.2 + 0 * t)
            for s in ST}
    assert fd.lambda_invariance(ctx({**soft, **same})).verdict == fd.REPRODUCED   # +6.7 % < 11.8 %
    off = dict(same, **{f"lambda5000_St{s:g}": summary(f"lambda5000_St{s:g}", St_e=s, lam=5000.0,
                                                       mean=lambda t: 3.6 + 0 * t) for s in (6.4, 12.8)})
    f = fd.lambda_invariance(ctx({**soft, **off}))
    assert f.verdict == fd.PARTLY and "5 of 7" in f.details[0]
    mesh = ["stokes_St0.4", "mesh_fine"]
    drifting = summary("mesh_fine", St_e=0.4, mean=lambda t: 3.0 * (1 + 0.0025 * t))   # +15.6 % on average
    m = fd.mesh_check(ctx({**soft, "mesh_fine": drifting}, mesh=mesh))
    assert m.verdict == fd.DIFFERS and "+25.0 %" in m.measured
    close = summary("mesh_fine", St_e=0.4, mean=lambda t: 3.0 * (1 + 0.001 * t))      # +6.3 % on average
    assert fd.mesh_check(ctx({**soft, "mesh_fine": close}, mesh=mesh)).verdict == fd.AGREES


def test_a_broken_summary_does_not_stop_the_others():
    runs = stokes(lambda s: 3.0)
    runs["stokes_St6.4"]["stats"]["t_plus"] = (T * 0.5).tolist()   # ends at t+ 50: no record at 100
    out = {f.key: f.verdict for f in fd.evaluate(ctx(runs))}
    assert out["st_mean_size_peak"] == fd.UNRESOLVED
    zero = stokes(lambda s: 0.0 if s == 0.4 else 3.0)
    lam = {f"lambda5000_St{s:g}": summary(f"lambda5000_St{s:g}", St_e=s, lam=5000.0) for s in ST}
    out = {f.key: f.verdict for f in fd.evaluate(ctx({**zero, **lam}))}
    assert out["lambda_invariance"] == fd.ERROR
    assert len(out) == len(fd.FINDINGS) - 1   # all but the mesh check, which has no pair here


def test_command_line_on_a_sweep(tmp_path):
    """The command writes findings.md, from a sweep file naming the knobs' committed realisations,
    and a bad entry is named."""
    sweep = json.loads((REPO / "examples/pipe/sweeps/reproduction.json").read_text())
    sweep["findings"]["scatter"]["summaries"] = str(REPO / "examples/pipe/knobs/summaries")
    out = tmp_path / "out"
    (out / "summaries").mkdir(parents=True)
    (out / "summaries" / "stokes_St0.4.json").write_text(json.dumps(summary("stokes_St0.4", St_e=0.4)))
    (out / "summaries" / "stokes_St0.8.json").write_text(json.dumps({"name": "stokes_St0.8", "failed": "unstable"}))
    f = tmp_path / "sweep.json"
    f.write_text(json.dumps(sweep))
    env = {"PYTHONPATH": str(REPO / "python")}
    r = subprocess.run([sys.executable, "-m", "jkrflow.findings", str(f), "-o", str(out)], env=env,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    text = (out / "findings.md").read_text()
    assert "(1 of 29 runs finished)" in text and "0.4: 3.00" in text and "failed: stokes_St0.8" in text
    sweep["findings"]["mesh"] = ["stokes_St0.4", "nonesuch"]
    f.write_text(json.dumps(sweep))
    r = subprocess.run([sys.executable, "-m", "jkrflow.findings", str(f), "-o", str(out)], env=env,
                       capture_output=True, text=True)
    assert r.returncode == 2 and "mesh must name two runs" in r.stderr
