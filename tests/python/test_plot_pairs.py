"""jkrflow.plot's paired overlay (the paper's Fig. 8): a colour per St_e, a line style per lambda,
each line holding its run's values, and the sweep's check of a paired set."""
import numpy as np
import pytest

from jkrflow import plot, sweep


def run(St_e, lam, k):
    t = np.linspace(0, 100, 11)
    return sweep.SummaryRun({"name": f"St{St_e}_lam{lam}", "params": {}, "settings": {"groups": {"St_e": St_e, "lam": lam}},
                             "stats": {"t_plus": t.tolist(), "mean_size": (2 + k * t / 100).tolist()},
                             "radial": {}, "r_edges": []})


def test_pairs_share_colour_by_st_and_style_by_lambda():
    runs = [run(0.4, 500.0, 1), run(0.4, 5000.0, 2), run(6.4, 500.0, 3), run(6.4, 5000.0, 4)]
    styles, labels = plot.pair_styles(runs, "St_e", "lambda")
    assert styles[0][0] == styles[1][0] != styles[2][0] == styles[3][0]
    assert styles[0][1] == styles[2][1] != styles[1][1] == styles[3][1]
    assert labels[1] == "St_e = 0.4, lambda = 5000"
    fig = plot.series(runs, "mean_size", labels, styles)
    lines = fig.axes[0].get_lines()
    assert [ln.get_linestyle() for ln in lines] == ["-", "--", "-", "--"]
    for ln, r in zip(lines, runs):
        assert ln.get_ydata().tolist() == r.stats["mean_size"].tolist()


def test_a_paired_set_needs_runs_and_a_group():
    base = {"runs": [{"name": "a", "St_e": 1.0}, {"name": "b", "St_e": 2.0}]}
    with pytest.raises(sweep.SweepError, match="style 'mesh' is not a group"):
        sweep.expand(dict(base, figures={"p": {"runs": ["a", "b"], "style": "mesh"}}))
    with pytest.raises(sweep.SweepError, match="must be a list of runs"):
        sweep.expand(dict(base, figures={"p": {"names": ["a", "b"]}}))
    with pytest.raises(sweep.SweepError, match="not in the sweep"):
        sweep.expand(dict(base, figures={"p": {"runs": ["a", "c"], "style": "St_e"}}))
    assert len(sweep.expand(dict(base, figures={"p": {"runs": ["a", "b"], "style": "St_e"}}))) == 2
