"""jkrflow.findings: each finding's verdict on made-up summaries built to hold or to break it, the
counts behind C_r/C, the counting tests' false-alarm rate, and the command line on a sweep file."""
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
SIGMA = {"fraction_in_agglomerates": 0.0125, "fraction_deposited": 0.006, "mean_size_rel": 0.03,
         "t_plus": 25.0, "runs": ["a", "b"]}


def c_of_counts(counts):
    """C_r/C as compute agglomerate writes it (lammps-plugin/models/agglomerate_stats.h,
    normalised_density with norm sections), restated: count over area 2k+1, over the mean density."""
    d = np.asarray(counts, float) / (2 * np.arange(len(counts)) + 1)
    return d / d.mean()


def summary(name, St_e=1.0, Ad=0.05, lam=500.0, fraction=lambda t: 0.5 + 0 * t, mean=lambda t: 3.0 + 0 * t,
            particles=None, agglomerates=None, n_p=3000):
    """A summary of the sweep's form: series of t+ and radial counts (10 sections) at every record."""
    f, m = fraction(T), mean(T)
    n_agg = np.rint(f * n_p / m)
    particles = np.full(10, n_p / 10.0) if particles is None else np.asarray(particles, float)
    agglomerates = np.full(10, 10.0) if agglomerates is None else np.asarray(agglomerates, float)
    return {"name": name, "settings": {"groups": {"St_e": St_e, "Ad": Ad, "lam": lam}},
            "stats": {"t_plus": T.tolist(), "fraction_in_agglomerates": f.tolist(), "mean_size": m.tolist(),
                      "fraction_deposited": (0.3 + 0 * T).tolist(), "n_particles": [n_p] * len(T),
                      "n_agglomerates": (agglomerates.sum() + 0 * n_agg).tolist()},
            "radial": {"C_particles": [c_of_counts(particles).tolist()] * len(T),
                       "C_agglomerates": [c_of_counts(agglomerates).tolist()] * len(T)},
            "headline": [{"t_plus": 100.0}]}


def spec(name, St_e, Ad, lam):
    return {"name": name, "groups": {"St_e": St_e, "Ad": Ad, "lam": lam}}


SETS = {"stokes": [f"stokes_St{s:g}" for s in ST], "adhesion": [f"adhesion_Ad{a:g}" for a in AD],
        "nonadhesive": [f"ad0_St{s:g}" for s in ST], "lambda": [f"lambda5000_St{s:g}" for s in ST]}
SPEC = {**{f"stokes_St{s:g}": spec(f"stokes_St{s:g}", s, 0.05, 500.0) for s in ST},
        **{f"adhesion_Ad{a:g}": spec(f"adhesion_Ad{a:g}", 1.0, a, 500.0) for a in AD},
        **{f"ad0_St{s:g}": spec(f"ad0_St{s:g}", s, 0.0, 500.0) for s in ST},
        **{f"lambda5000_St{s:g}": spec(f"lambda5000_St{s:g}", s, 0.1256, 5000.0) for s in ST},
        "mesh_fine": spec("mesh_fine", 0.4, 0.05, 500.0)}


def ctx(summaries, mesh=None):
    return {"summaries": summaries, "spec": SPEC, "sets": SETS, "sigma": SIGMA, "mesh": mesh}


def stokes(mean_of_st, fraction_of_st=lambda st: 0.6):
    return {f"stokes_St{s:g}": summary(f"stokes_St{s:g}", St_e=s, mean=lambda t, s=s: mean_of_st(s) + 0 * t,
                                       fraction=lambda t, s=s: fraction_of_st(s) + 0 * t) for s in ST}


def test_counts_are_recovered_from_c_r_over_c():
    counts = np.array([1, 4, 9, 10, 22, 30, 41, 40, 60, 95], float)
    sm = summary("x", agglomerates=counts)
    np.testing.assert_allclose(fd.radial_counts(sm, "C_agglomerates", 100.0), counts, rtol=1e-12)
    assert fd.radial_counts(sm, "C_agglomerates", 150.0) is None   # no record near t+ = 150


def test_sigma_of_the_knobs_realisations():
    """One run's sigma from the committed knob realisations, against their t+ = 25 values as
    examples/pipe/knobs/table.md prints them (4 digits)."""
    names = ["reference", "seed2019", "seed2020", "flow2019"]
    sms = [json.loads((REPO / "examples/pipe/knobs/summaries" / f"{n}.json").read_text()) for n in names]
    s = fd.scatter_sigma(sms)
    assert s["t_plus"] == pytest.approx(25.0, abs=0.01)
    assert s["fraction_in_agglomerates"] == pytest.approx(np.std([0.5667, 0.5357, 0.5457, 0.5500], ddof=1), abs=1e-4)
    sizes = [2.787, 2.622, 2.611, 2.705]
    assert s["mean_size_rel"] == pytest.approx(np.std(sizes, ddof=1) / np.mean(sizes), abs=2e-4)
    with pytest.raises(fd.FindingsError, match="two or more"):
        fd.scatter_sigma(sms[:1])


def test_range_limit_is_the_studentized_range():
    # the 95 % point of the range of 5 normal draws: 3.86 sigma (tables of the studentized range, df = infinity)
    assert fd.range_limit(5) == pytest.approx(3.86, abs=0.01)


def test_uniform_test_false_alarms_at_about_five_percent():
    rng = np.random.default_rng(1)
    area = (2 * np.arange(10) + 1) / 100.0
    rejected = sum(not fd.uniform_test(rng.multinomial(400, area))[0] for _ in range(2000))
    assert 0.03 < rejected / 2000 < 0.075
    # a profile with a wall section twice as dense is found out at this count
    p = area.copy()
    p[-1] *= 2
    assert not fd.uniform_test(np.rint(400 * p / p.sum()))[0]
    # and too few counts do not decide
    assert fd.uniform_test(np.array([0, 0, 0, 1, 0, 1, 0, 1, 0, 1]))[0] is None


def test_mean_size_peak():
    at64 = fd.st_mean_size_peak(ctx(stokes(lambda s: 5.0 - abs(math.log2(s / 6.4)) * 0.4)))
    assert at64.verdict == fd.REPRODUCED
    low = fd.st_mean_size_peak(ctx(stokes(lambda s: 5.0 - math.log2(s / 0.4) * 0.3)))
    assert low.verdict == fd.NOT and "at St_e = 0.4" in low.measured
    # the peak at 3.2, 6.4 within 2 sqrt(2) sigma (8.5 % of 5.0 = 0.42) of it: reproduced; 0.5 below: not
    near = {3.2: 5.0, 6.4: 4.7}
    assert fd.st_mean_size_peak(ctx(stokes(lambda s: near.get(s, 3.0)))).verdict == fd.REPRODUCED
    far = {3.2: 5.0, 6.4: 4.5}
    assert fd.st_mean_size_peak(ctx(stokes(lambda s: far.get(s, 3.0)))).verdict == fd.NOT
    some = stokes(lambda s: 3.0)
    del some["stokes_St25.6"]
    f = fd.st_mean_size_peak(ctx(some))
    assert f.verdict == fd.NOT_RUN and "stokes_St25.6" in " ".join(f.details)


def test_fraction_plateau_then_fall():
    plateau = lambda s: 0.60 + 0.01 * (s == 1.6) if s <= 6.4 else 0.60 - 0.15 * math.log2(s / 6.4)
    assert fd.st_fraction_plateau(ctx(stokes(lambda s: 3.0, plateau))).verdict == fd.REPRODUCED
    # rising by 0.1 up to 6.4: the range 0.1 is beyond 3.86 sigma = 0.048, the fall holds: partly
    rising = lambda s: 0.5 + 0.1 * math.log2(s / 0.4) / 4 if s <= 6.4 else 0.6 - 0.15 * math.log2(s / 6.4)
    assert fd.st_fraction_plateau(ctx(stokes(lambda s: 3.0, rising))).verdict == fd.PARTLY
    flat = lambda s: 0.6
    assert fd.st_fraction_plateau(ctx(stokes(lambda s: 3.0, flat))).verdict == fd.PARTLY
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
    high_floor = adhesion(lambda a, t: 0.05 + 0.7 * math.log2(a / 0.001) / 6 + 0 * t)
    assert fd.ad_fraction_range(ctx(high_floor)).verdict == fd.PARTLY
    # still rising after t+ 80 by 0.1 per 20 t+: not steady
    rising = adhesion(lambda a, t: 0.3 + 0.005 * t)
    assert fd.ad_fraction_steady(ctx(rising)).verdict == fd.NOT
    # a jump of one particle per agglomerate at t+ 95 for the three most adhesive: 33 % > 8.5 %
    growing = adhesion(lambda a, t: 0.3 + 0 * t, mean_of=lambda a, t: 3.0 + 1.0 * (t > 95) * (a > 0.01))
    f = fd.ad_mean_size_steady(ctx(growing))
    assert f.verdict == fd.PARTLY and "4 of 7" in f.details[0]


def test_ad0_below_three_per_mille():
    runs = {f"ad0_St{s:g}": summary(f"ad0_St{s:g}", St_e=s, Ad=0.0, fraction=lambda t: 0.002 + 0 * t) for s in ST}
    assert fd.ad0_fraction(ctx(runs)).verdict == fd.REPRODUCED
    runs["ad0_St3.2"] = summary("ad0_St3.2", St_e=3.2, Ad=0.0, fraction=lambda t: 0.004 * (t > 50))
    assert fd.ad0_fraction(ctx(runs)).verdict == fd.NOT
    one = {"ad0_St0.4": runs["ad0_St0.4"]}
    assert fd.ad0_fraction(ctx(one)).verdict == fd.NOT_RUN


def profile(n, density):
    area = 2 * np.arange(10) + 1.0
    w = area * np.asarray(density, float)
    return np.rint(n * w / w.sum())


def test_radial_regimes():
    centre = profile(600, [2.5, 2.6, 2.8, 2.6, 1.3, 1.0, 0.9, 0.9, 0.9, 0.9])
    uniform = profile(600, [1.0] * 10)
    wall = profile(600, [1.0] * 9 + [3.0])
    runs = adhesion(lambda a, t: 0.3 + 0 * t, radial={0.002: centre, 0.016: uniform, 0.064: wall})
    f = fd.radial_regimes(ctx(runs))
    assert f.verdict == fd.REPRODUCED, f.measured
    swapped = adhesion(lambda a, t: 0.3 + 0 * t, radial={0.002: wall, 0.016: centre, 0.064: uniform})
    assert fd.radial_regimes(ctx(swapped)).verdict == fd.NOT
    few = adhesion(lambda a, t: 0.3 + 0 * t, radial={0.002: profile(8, [1.0] * 10), 0.016: uniform, 0.064: wall})
    assert fd.radial_regimes(ctx(few)).verdict == fd.PARTLY
    assert fd.NOT_RUN == fd.radial_regimes(ctx({k: v for k, v in runs.items() if "0.064" not in k})).verdict


def test_particles_radial_fig5():
    def runs(profiles):
        return {f"ad0_St{s:g}": summary(f"ad0_St{s:g}", St_e=s, Ad=0.0, particles=profiles(s)) for s in ST}
    paper = lambda s: profile(3000, ([1.6, 1.5, 1.4, 1.3, 1.2, 0.9, 0.8, 0.8, 0.8, 2.0] if s == 6.4
                                     else [1.0] * 9 + [2.0]))
    assert fd.particles_radial(ctx(runs(paper))).verdict == fd.REPRODUCED
    no_wall = lambda s: profile(3000, [1.0] * 10)   # uniform, but no wall peak and no centre at 6.4
    assert fd.particles_radial(ctx(runs(no_wall))).verdict == fd.PARTLY
    outwards = lambda s: profile(3000, [0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.0])
    assert fd.particles_radial(ctx(runs(outwards))).verdict == fd.NOT
    flat_64 = lambda s: profile(3000, [1.0] * 9 + [2.0])
    assert fd.particles_radial(ctx(runs(flat_64))).verdict == fd.PARTLY


def test_lambda_invariance_and_mesh():
    soft = stokes(lambda s: 3.0)
    same = {f"lambda5000_St{s:g}": summary(f"lambda5000_St{s:g}", St_e=s, lam=5000.0, mean=lambda t: 3.1 + 0 * t)
            for s in ST}
    assert fd.lambda_invariance(ctx({**soft, **same})).verdict == fd.REPRODUCED   # +3.3 % < 8.5 %
    off = dict(same, **{"lambda5000_St6.4": summary("lambda5000_St6.4", St_e=6.4, lam=5000.0,
                                                    mean=lambda t: 3.5 + 0 * t)})
    f = fd.lambda_invariance(ctx({**soft, **off}))
    assert f.verdict == fd.PARTLY and "6 of 7" in f.details[0]
    mesh = ["stokes_St0.4", "mesh_fine"]
    drifting = summary("mesh_fine", St_e=0.4, mean=lambda t: 3.0 * (1 + 0.002 * t))   # +5 % at t+ 25, +20 % at 100
    m = fd.mesh_check(ctx({**soft, "mesh_fine": drifting}, mesh=mesh))
    assert m.verdict == fd.NOT and "+20.0 %" in m.measured
    close = summary("mesh_fine", St_e=0.4, mean=lambda t: 3.0 * (1 + 0.0006 * t))       # at most +6 % < 8.5 %
    assert fd.mesh_check(ctx({**soft, "mesh_fine": close}, mesh=mesh)).verdict == fd.REPRODUCED


def test_command_line_on_a_sweep(tmp_path):
    """The command writes findings.md, from a sweep file naming the knobs' committed realisations,
    and a bad entry is named."""
    sweep = json.loads((REPO / "examples/pipe/sweeps/reproduction.json").read_text())
    sweep["findings"]["scatter"]["summaries"] = str(REPO / "examples/pipe/knobs/summaries")
    out = tmp_path / "out"
    (out / "summaries").mkdir(parents=True)
    sm = summary("stokes_St0.4", St_e=0.4)
    (out / "summaries" / "stokes_St0.4.json").write_text(json.dumps(sm))
    f = tmp_path / "sweep.json"
    f.write_text(json.dumps(sweep))
    env = {"PYTHONPATH": str(REPO / "python")}
    r = subprocess.run([sys.executable, "-m", "jkrflow.findings", str(f), "-o", str(out)], env=env,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    text = (out / "findings.md").read_text()
    assert "(1 of 29 runs finished)" in text and "0.4: 3.00" in text
    sweep["findings"]["mesh"] = ["stokes_St0.4", "nonesuch"]
    f.write_text(json.dumps(sweep))
    r = subprocess.run([sys.executable, "-m", "jkrflow.findings", str(f), "-o", str(out)], env=env,
                       capture_output=True, text=True)
    assert r.returncode == 2 and "mesh must name two runs" in r.stderr
