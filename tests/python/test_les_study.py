"""jkrflow.les_study on a tiny matrix: two cases of 320 cells (LUST + WALE, and linear without an
SGS model at another time step) run, the table and the figure are written, and a second call
skips the finished cases (resume)."""
import json
import os
import subprocess
import sys

import pytest

from jkrflow import les_study

SOLVER = os.environ.get("JKRFLOW_LESDEMFOAM", "")

TINY = {"defaults": {"cells": [16, 4, 4], "length": 2.0, "spinup": 0.05, "average": 0.1},
        "cases": [{"name": "lust_wale"},
                  {"name": "linear_none", "scheme": "linear", "sgs": "none", "steps_per_tplus": 200}]}


def test_bad_matrices_are_named():
    for bad, match in (({"cases": [{"name": "a", "scheme": "QUICK"}]}, "scheme 'QUICK'"),
                       ({"cases": [{"name": "a", "sgs": "Smagorinsky"}]}, "sgs 'Smagorinsky'"),
                       ({"cases": [{"name": "a"}, {"name": "a"}]}, "used twice"),
                       ({"cases": [{"name": "a", "mesh": 3}]}, "unknown keys"),
                       ({"cases": [{"name": "a", "cells": [10, 4, 4]}]}, "multiple of 4"),
                       ({"cases": [{"name": "a", "ncfd": 0}]}, "ncfd"),
                       ({"cases": [{"name": "a", "ncfd": 1.5}]}, "ncfd"),
                       ({"cases": [{"name": "a", "steps_per_tplus": "160"}]}, "steps_per_tplus must be a number"),
                       ({"cases": [{"name": "a", "cells": [48, 12]}]}, "cells must be"),
                       ({"cases": [{"name": "a", "series": "Mesh"}]}, "series 'Mesh'"),
                       ({"cases": [{"name": "a", "series": "mesh"},
                                   {"name": "b", "series": "mesh", "scheme": "linear"}]}, r"differs from a in \['scheme'\]"),
                       ({"cases": []}, "no cases")):
        with pytest.raises(ValueError, match=match):
            les_study.settings(bad)


@pytest.mark.skipif(not SOLVER, reason="JKRFLOW_LESDEMFOAM not set")
def test_tiny_matrix_writes_the_table_and_resumes(tmp_path):
    matrix = tmp_path / "tiny.json"
    matrix.write_text(json.dumps(TINY))
    out = tmp_path / "study"
    cmd = [sys.executable, "-m", "jkrflow.les_study", str(matrix), "-o", str(out)]
    first = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ))
    assert first.returncode == 0, first.stdout + first.stderr
    assert "2 cases, 0 done (skipped), 2 to run" in first.stdout
    table = (out / "table.md").read_text()
    assert table.count("\n| lust_wale |") == 1 and table.count("\n| linear_none |") == 1
    assert (out / "profiles.png").stat().st_size > 0
    rows = (out / "table.csv").read_text().splitlines()
    assert len(rows) == 3 and rows[0].startswith("case,cells,")
    for name in ("lust_wale", "linear_none"):
        s = json.loads((out / "summaries" / f"{name}.json").read_text())
        assert s["cells"] == 320 and s["stats"]["re_tau"] > 0 and s["seconds_per_tplus"] > 0
        assert s["memory_mib"] > 0 and s["courant_max"] > 0
    none = (out / "runs" / "linear_none" / "cfd")
    assert "laminar" in (none / "constant" / "turbulenceProperties").read_text()
    assert "Gauss linear;" in (none / "system" / "fvSchemes").read_text().split("div(phi,U)")[1].split("\n")[0]
    stamp = (out / "summaries" / "lust_wale.json").stat().st_mtime_ns
    second = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ))
    assert second.returncode == 0 and "2 cases, 2 done (skipped), 0 to run" in second.stdout
    assert (out / "summaries" / "lust_wale.json").stat().st_mtime_ns == stamp
    # --restat recomputes the statistics from the run folders: the same numbers again (to 1e-12:
    # numpy's sums may round the last bit differently with the arrays' alignment; seen once in CI)
    before = json.loads((out / "summaries" / "lust_wale.json").read_text())
    third = subprocess.run(cmd + ["--restat"], capture_output=True, text=True, env=dict(os.environ))
    assert third.returncode == 0 and "lust_wale: statistics recomputed" in third.stdout, third.stdout + third.stderr
    after = json.loads((out / "summaries" / "lust_wale.json").read_text())
    assert same_numbers(after["stats"], before["stats"]) and len(after["stats"]["re_tau_halves"]) == 2


def same_numbers(a, b, rel=1e-12):
    """a equals b, floats to `rel` relative (nested dicts and lists)."""
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(same_numbers(a[k], b[k], rel) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(same_numbers(x, y, rel) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        return a == pytest.approx(b, rel=rel, abs=0)
    return a == b


def _summary(name, cells, re_tau_factor, u_factor, seconds, courant=0.4, series="mesh"):
    """A synthetic finished case: the DNS reference's profile scaled by u_factor at Re_tau scaled by
    re_tau_factor."""
    import numpy as np
    from jkrflow import pipe
    ref = pipe.dns.at_bulk_reynolds(1e4)
    re_tau = re_tau_factor * ref.re_tau
    y = np.geomspace(1, 0.9 * re_tau, 50)
    s = dict(les_study.DEFAULTS, name=name, series=series)
    return {"settings": s, "cells": cells, "seconds_per_tplus": seconds, "courant_max": courant, "memory_mib": 100,
            "resolution_at_blasius": {"dr_wall+": 1, "dtheta+": 20, "dx+": 30},
            "stats": {"re_tau": re_tau, "re_tau_stderr": 1.0, "re_tau_halves": [re_tau - 1, re_tau + 1],
                      "y_plus": y.tolist(), "U_plus": (u_factor * ref.U(y)).tolist(), "u_rms_plus": ref.u_rms(y).tolist(),
                      "U_centre_over_U_bulk": 1.28, "u_rms_plus_peak": 2.69, "u_rms_plus_peak_y_plus": 15.0}}


def test_trend_fits_the_mesh_series_and_extrapolates_to_the_target(tmp_path):
    # errors 0.2 (N/1e4)^-0.5: 5 % at N = 1e4 * 16 = 1.6e5 cells; 1 us per cell-step at 160 steps
    # per t+; the finest mesh (4e4) at Co 0.4: at 1.6e5 cells Co would be 0.4 * 4^(1/3) = 0.635,
    # so 160 * 0.635/0.5 = 203.2 steps per t+
    err = lambda n: 0.2 * (n / 1e4) ** -0.5
    cases = [_summary(f"m{n}", n, 1 - err(n), 1 + err(n), 1e-6 * n * 160) for n in (10000, 40000)]
    cases.append(_summary("other", 20000, 0.5, 2.0, 1.0, series=""))          # not in the series: ignored
    t = les_study.trend(cases)
    assert t["cases"] == ["m10000", "m40000"]
    f = t["fits"]["Re_tau"]
    assert f["exponent"] == pytest.approx(0.5, rel=1e-9) and f["cells_at_5_percent"] == pytest.approx(1.6e5, rel=1e-9)
    assert f["steps_per_tplus_at_5_percent"] == pytest.approx(160 * 0.4 * 4 ** (1 / 3) / 0.5, rel=1e-9)
    assert f["seconds_per_tplus_at_5_percent"] == pytest.approx(1e-6 * 1.6e5 * f["steps_per_tplus_at_5_percent"], rel=1e-9)
    assert t["fits"]["U+ (log band)"]["cells_at_5_percent"] == pytest.approx(1.6e5, rel=1e-6)
    # the cost is counted in core-seconds: the finest case on 2 ranks in half the wall time costs the same
    two = [dict(c, settings=dict(c["settings"])) for c in cases[:2]]
    two[1]["settings"]["ncfd"], two[1]["seconds_per_tplus"] = 2, two[1]["seconds_per_tplus"] / 2
    assert les_study.trend(two)["seconds_per_cell_step"] == pytest.approx(t["seconds_per_cell_step"], rel=1e-12)
    les_study.write_table(tmp_path, cases)
    les_study.write_figure(tmp_path, cases, t)
    text = (tmp_path / "table.md").read_text()
    assert "5 % at N ~ 1.6e+05 cells" in text and (tmp_path / "trend.png").stat().st_size > 0
    assert "| m40000 |" in text and "misses Re_tau, U+" in text
    # the README's marked regions get the main columns and the trend; a second write changes nothing
    readme = tmp_path / "README.md"
    readme.write_text("intro\n<!-- les_study:table -->\nold\n<!-- /les_study:table -->\nmid\n"
                      "<!-- les_study:trend -->\n<!-- /les_study:trend -->\nend\n")
    les_study.write_readme(readme, cases, t)
    once = readme.read_text()
    assert "| m40000 | 40000 |" in once and "old" not in once and "5 % at N ~ 1.6e+05 cells" in once
    assert once.startswith("intro\n") and "\nmid\n" in once and once.endswith("end\n")
    les_study.write_readme(readme, cases, t)
    assert readme.read_text() == once
    (tmp_path / "bare.md").write_text("no markers\n")
    with pytest.raises(SystemExit, match="no <!-- les_study:table -->"):
        les_study.write_readme(tmp_path / "bare.md", cases, t)
    # a case at the reference meets every target
    assert les_study.meets_targets(les_study.fidelity(_summary("ok", 1, 1.0, 1.0, 1.0))) == "all"
    # one mesh is no trend
    assert les_study.trend(cases[:1]) is None


def test_trend_refuses_to_extrapolate_what_does_not_converge():
    flat = [_summary("a", 10000, 0.880, 1.1, 1.0), _summary("b", 40000, 0.881, 1.1, 4.0)]
    assert "hardly falls" in les_study.trend(flat)["fits"]["Re_tau"]["no_extrapolation"]
    sign = [_summary("a", 10000, 0.9, 1.1, 1.0), _summary("b", 40000, 1.02, 1.1, 4.0)]
    assert "changes sign" in les_study.trend(sign)["fits"]["Re_tau"]["no_extrapolation"]
    # two meshes of the same cell count (a grading variant) and a third: no crash, all fitted
    tie = [_summary("a", 10000, 0.8, 1.2, 1.0), _summary("a2", 10000, 0.82, 1.2, 1.0), _summary("b", 40000, 0.9, 1.1, 4.0)]
    assert les_study.trend(tie)["fits"]["Re_tau"]["points"] == 3


def test_a_case_says_what_its_mesh_is_measured_to_be_worth(tmp_path):
    from jkrflow import pipe
    s = _summary("m40k", 40000, 0.8, 1.25, 1.0)
    s["settings"].update(cells=[96, 16, 24], expansion=1.2, length=2.0)
    (tmp_path / "summaries").mkdir()
    (tmp_path / "summaries" / "m40k.json").write_text(json.dumps(s))
    mesh = pipe.mesh.PipeMesh(96, 16, 24, length_over_d=2.0, expansion=1.2)
    text = les_study.fidelity_text(mesh, 1e4, study=tmp_path)
    assert "case m40k" in text and "-20 % against the pipe DNS's 315" in text and "U+ within 25 %" in text
    assert "other runs" not in text
    # a second realisation with a longer window is the one quoted, the other named beside it
    long = _summary("m40k_long", 40000, 0.9, 1.1, 1.0)
    long["settings"].update(cells=[96, 16, 24], expansion=1.2, length=2.0, spinup=30.0)
    (tmp_path / "summaries" / "m40k_long.json").write_text(json.dumps(long))
    text = les_study.fidelity_text(mesh, 1e4, study=tmp_path)
    assert "case m40k_long, 30 + 30 t+" in text and "(other runs: 252)" in text and "-10 % against" in text
    other = pipe.mesh.PipeMesh(96, 16, 24, length_over_d=4.0, expansion=1.2)
    assert "not measured" in les_study.fidelity_text(other, 1e4, study=tmp_path)
    assert "not measured" in les_study.fidelity_text(mesh, 1e4, steps_per_tplus=80, study=tmp_path)


@pytest.mark.skipif(not SOLVER, reason="JKRFLOW_LESDEMFOAM not set")
def test_a_failing_solver_is_a_result_not_the_end_of_the_study(tmp_path, monkeypatch):
    def diverges(cfd, ncfd, log):
        raise les_study.SolverFailed("lesDemFoam failed (1) in x:\nTime = 1e-5\n--> FOAM FATAL ERROR: Maximum number "
                                     "of iterations exceeded\n")
    monkeypatch.setattr(les_study, "run_solver", diverges)
    s = les_study.settings(TINY)[0]
    summary = les_study.run_case(tmp_path, s)
    assert summary["failed"].startswith("lesDemFoam stopped: --> FOAM FATAL ERROR: Maximum number of iterations")
    stored = json.loads((tmp_path / "summaries" / "lust_wale.json").read_text())
    assert stored["failed"] == summary["failed"] and "stats" not in stored
    ok = _summary("ok", 40000, 0.9, 1.1, 1.0)
    les_study.write_table(tmp_path, [stored, ok])
    les_study.write_figure(tmp_path, [stored, ok])
    table = (tmp_path / "table.md").read_text()
    row = next(l for l in table.splitlines() if l.startswith("| lust_wale |"))
    assert row.count("| failed ") >= 8 and "| 320 | 16 4 4 |" in row
    assert "Failed: lust_wale: lesDemFoam stopped" in table and "| ok |" in table


def test_a_solver_that_never_starts_ends_the_study_and_one_that_stops_is_a_result(tmp_path, monkeypatch):
    # a stand-in solver: exits 1 before it completes a time step (the set-up: MPI, a dictionary),
    # is killed (137: SIGKILL via mpiexec), or exits 1 after a step (an unstable setting)
    fake = tmp_path / "fake_solver"
    log = tmp_path / "log"
    step = "echo 'Time = 1e-05'\necho 'ExecutionTime = 0.1 s  ClockTime = 0 s'\n"
    # a floating-point exception after a step (OpenFOAM re-raises SIGFPE: exit status -8 on one
    # rank) is the setting's failure too; SIGTERM from outside is not
    for body, raised in (("echo 'Time = 1e-05'\nexit 1\n", RuntimeError), (step + "exit 137\n", RuntimeError),
                         (step + "echo 'FOAM FATAL ERROR'\nexit 1\n", les_study.SolverFailed),
                         (step + "echo 'Floating point exception'\nkill -FPE $$\n", les_study.SolverFailed),
                         (step + "kill -TERM $$\n", RuntimeError)):
        fake.write_text("#!/bin/sh\n" + body)
        fake.chmod(0o755)
        monkeypatch.setenv("JKRFLOW_LESDEMFOAM", str(fake))
        with pytest.raises(raised) as err:
            les_study.run_solver(tmp_path, 1, log)
        assert type(err.value) is raised
        assert ("did not run" in str(err.value)) == (raised is RuntimeError)


def test_an_edited_case_is_not_resumed_from_its_old_summary(tmp_path):
    out = tmp_path / "study"
    (out / "summaries").mkdir(parents=True)
    s = les_study.settings(TINY)[0]
    les_study.write_summary(out / "summaries" / "lust_wale.json", {"settings": s, "cells": 320, "stats": {}})
    edited = {"defaults": TINY["defaults"], "cases": [{"name": "lust_wale", "scheme": "linear", "steps_per_tplus": 80}]}
    matrix = tmp_path / "m.json"
    matrix.write_text(json.dumps(edited))
    for extra in ([], ["--dry-run"], ["--report"]):
        with pytest.raises(SystemExit, match=r"lust_wale: its summary was run with other settings \(scheme, "
                                             r"steps_per_tplus differ"):
            les_study.main([str(matrix), "-o", str(out)] + extra)
    assert les_study.settings_differ({"settings": dict(s, series="mesh")}, s) == []   # the series is not a setting


def test_the_failure_reason_is_the_line_that_says_why():
    fatal = ("Time = 1\ntime step continuity errors : sum local = 1e-9\n--> FOAM FATAL ERROR:\n"
             "Maximum number of iterations exceeded\n\n    From function ...\n")
    assert les_study.failure_reason(fatal) == "--> FOAM FATAL ERROR: Maximum number of iterations exceeded"
    fpe = "Time = 1\n#0  Foam::error::printStack(Foam::Ostream&)\n#1  Foam::sigFpe::sigHandler(int)\nFloating point exception\n"
    assert les_study.failure_reason(fpe) == "Floating point exception"
    banner = ("Time = 1\nsome last word\ntime step continuity errors : sum local = 1\n-----\n"
              "MPI_ABORT was invoked on rank 0\nwith errorcode 1.\n")
    assert les_study.failure_reason(banner) == "some last word"


def test_failed_cases_in_the_table_readme_and_trend_without_a_solver(tmp_path):
    failed = {"settings": dict(les_study.DEFAULTS, name="bad", series="mesh"), "cells": 20000,
              "resolution_at_blasius": {"dr_wall+": 1, "dtheta+": 20, "dx+": 30}, "failed": "lesDemFoam stopped: x"}
    cases = [failed] + [_summary(f"m{n}", n, 0.8, 1.2, 1.0) for n in (10000, 40000)]
    t = les_study.trend(cases)
    assert t["cases"] == ["m10000", "m40000"]
    les_study.write_table(tmp_path, cases)
    readme = tmp_path / "README.md"
    readme.write_text("<!-- les_study:table -->\n<!-- /les_study:table -->\n<!-- les_study:trend -->\n<!-- /les_study:trend -->\n")
    les_study.write_readme(readme, cases, t)
    row = next(l for l in readme.read_text().splitlines() if l.startswith("| bad |"))
    assert "| failed |" in row and "| 20000 |" in row
    assert "Failed: bad: lesDemFoam stopped: x" in (tmp_path / "table.md").read_text()
    # the uncertainty is the larger of the correlated error and half the halves' difference
    s = _summary("u", 1, 1.0, 1.0, 1.0)
    s["stats"].update(re_tau_stderr_correlated=0.5, re_tau_halves=[300.0, 306.0])
    assert les_study.re_tau_uncertainty(s) == 3.0
    s["stats"].update(re_tau_stderr_correlated=4.0)
    assert les_study.re_tau_uncertainty(s) == 4.0


def test_a_case_cut_across_the_axis_is_rerun():
    # Summaries of two-rank cases from before the cross-section decomposition record none: they were
    # cut across the axis (processorCyclic), and a resume reruns them; one-rank and failed ones stand.
    assert les_study.axis_cut({"settings": {"ncfd": 2}, "stats": {}})
    assert not les_study.axis_cut({"settings": {"ncfd": 2}, "decomposition": [1, 2, 1], "stats": {}})
    assert not les_study.axis_cut({"settings": {"ncfd": 1}, "stats": {}})
    assert not les_study.axis_cut({"settings": {"ncfd": 2}, "failed": "x"})
