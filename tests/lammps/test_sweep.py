"""jkrflow.sweep on a two-run micro sweep: a tiny pipe mesh (48 x 8 x 16 cells, L = 2D), 0.3 t+ of
shared spin-up and 0.2 t+ coupled per run, two values of Ad. The CSV, the table and the overlay
figures are written; a sweep killed during its second run resumes without rerunning the first;
a summary whose settings were edited stops the sweep naming the key; bad entries are named."""
import csv
import json
import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest

from jkrflow import h5, pipe, sweep

LESDEMFOAM = os.environ.get("JKRFLOW_LESDEMFOAM", "")
needs_solver = pytest.mark.skipif(not os.access(LESDEMFOAM, os.X_OK), reason="lesDemFoam not built")

# examples/pipe/sweeps/micro.json: the README's trial sweep
MICRO = json.loads((pathlib.Path(__file__).resolve().parents[2] / "examples" / "pipe" / "sweeps" / "micro.json").read_text())


def start(spec, out):
    path = out.parent / "sweep.json"
    path.write_text(json.dumps(spec))
    return subprocess.Popen([sys.executable, "-m", "jkrflow.sweep", str(path), "-o", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=dict(os.environ),
                            start_new_session=True)


@needs_solver
def test_micro_sweep_writes_its_outputs_and_resumes_after_a_kill(tmp_path):
    out = tmp_path / "out"
    first = out / "summaries" / "Ad=0.json"
    spec = dict(MICRO, restart_plus=0.05)   # restart files every 8 CFD steps of the 32: 4000 DEM steps
    # Killed (the whole process group: LAMMPS and the solver too) once the first run's summary
    # is written and the second run's progress record is past its restart file at t+ = 0.1; the
    # record read after the kill is the one the resumed sweep finds (only the sweep writes it).
    proc = start(spec, out)
    lines = []
    for line in proc.stdout:
        lines.append(line)
        if "run 2/2 Ad=0.05" in line and "t+ =   0.100" in line:
            break
    record = out / "runs" / "Ad=0.05" / "resume.json"
    seen = lambda: json.loads(record.read_text())["segments"][-1]["last_step"]
    deadline = time.time() + 300
    while proc.poll() is None and seen() <= 8000 and time.time() < deadline:
        time.sleep(0.01)
    assert proc.poll() is None, "".join(lines) + proc.stdout.read()   # still in its second run
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    last = seen()
    text = "".join(lines)
    assert 8000 < last < 16000, text
    # The latest restart file before the last step seen: LAMMPS 2025 prints a step's thermo line
    # before it writes that step's restart file, so one at the step seen may be cut short.
    restart = max(r for r in (4000, 8000, 12000) if r < last)
    assert first.exists() and not (out / "summaries" / "Ad=0.05.json").exists(), text
    assert text.count("spin-up Re10000_48x8x16") == 2          # started and done, once for both runs
    assert not (out / "runs" / "Ad=0" / "resume.json").exists()   # finished: a deleted summary reruns it whole
    mtime = first.stat().st_mtime_ns
    # Resumed: the first run is not run again, the second continues from restart.{restart}
    # (t+ = 0.1, or 0.15 on a record that got that far) and finishes; pipe.h5 holds each record once.
    proc = start(spec, out)
    text = proc.communicate(timeout=900)[0]
    assert proc.returncode == 0, text
    assert "2 runs, 1 already done, 1 to run" in text and "Ad=0:" not in text and "spin-up" not in text
    assert f"continued from restart.{restart} (t+ = {restart / 80000:g})" in text, text   # 8000 DEM steps per 0.1 t+
    assert first.stat().st_mtime_ns == mtime
    steps = h5.load(out / "runs" / "Ad=0.05" / "pipe.h5").stats["step"].tolist()
    assert steps == [0, 8000, 16000], text
    sm = json.loads((out / "summaries" / "Ad=0.05.json").read_text())
    segs = sm["segments"]
    assert [s["from_tplus"] for s in segs] == [0.0, pytest.approx(restart / 80000, rel=1e-9)] and segs[1]["to_tplus"] == 0.2
    assert sm["wall_s"] == pytest.approx(segs[0]["wall_s"] + segs[1]["wall_s"], rel=1e-9)
    assert sm["cost_tplus"] == pytest.approx(0.2 - restart / 80000, rel=1e-9) and sm["cost_wall_s"] == segs[1]["wall_s"]
    assert (out / "runs" / "Ad=0.05" / "log.lammps.0").exists() and not (out / "runs" / "Ad=0.05" / "resume.json").exists()
    rows = list(csv.DictReader(open(out / "headline.csv")))
    assert [(r["run"], float(r["t_plus"])) for r in rows] == [("Ad=0", pytest.approx(0.1, abs=0.01)),
                                                             ("Ad=0", pytest.approx(0.2, abs=0.01)),
                                                             ("Ad=0.05", pytest.approx(0.1, abs=0.01)),
                                                             ("Ad=0.05", pytest.approx(0.2, abs=0.01))]
    assert {float(r["Ad"]) for r in rows} == {0.0, 0.05} and all(int(r["n_p"]) == 3000 for r in rows)
    for name in ("fraction.png", "mean_size.png", "deposited.png", "radial_agglomerates.png"):
        assert (out / "figures" / "all" / name).stat().st_size > 1000
    table = (out / "table.md").read_text()
    assert "2 of 2 runs finished" in table and "| Ad=0.05 | 0.05 |" in table
    sm = json.loads((out / "summaries" / "Ad=0.05.json").read_text())
    assert sm["stats"]["t_plus"][-1] == pytest.approx(0.2, rel=1e-6) and sm["wall_s"] > 0
    assert len(sm["radial"]["C_agglomerates"]) == len(sm["stats"]["t_plus"])
    # --report rebuilds the outputs from the summaries alone (the run folders may be gone).
    for f in (out / "runs").iterdir():
        for g in f.iterdir():
            if g.name == "pipe.h5":
                g.unlink()
    (out / "headline.csv").unlink()
    assert sweep.main([str(tmp_path / "sweep.json"), "-o", str(out), "--report"]) == 0
    assert len(list(csv.DictReader(open(out / "headline.csv")))) == 4
    # An edited entry whose summary exists: named, nothing run.
    edited = dict(MICRO, defaults={"St_e": 2.0, "lam": 500.0})
    (tmp_path / "edited.json").write_text(json.dumps(edited))
    proc = subprocess.run([sys.executable, "-m", "jkrflow.sweep", str(tmp_path / "edited.json"), "-o", str(out)],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "run Ad=0: its summary" in proc.stderr and "(groups)" in proc.stderr


def test_expand_resolves_rows_scale_and_grid():
    runs = sweep.expand({"scale": {"eps": 0.01, "length": 2.0, "mesh": "demo", "tplus": 5},
                         "runs": [{"name": "row12", "row": 12}],
                         "grid": {"St_e": [0.4, 0.8], "Ad": [0.0]}})
    assert [r["name"] for r in runs] == ["row12", "St_e=0.4,Ad=0", "St_e=0.8,Ad=0"]
    g = runs[0]["groups"]   # Table 2 row 12: St_e 6.4, lambda 500, Ad 0.05; the scale's eps and L/D
    assert (g["St_e"], g["lam"], g["Ad"], g["eps"], g["length_over_d"]) == (6.4, 500.0, 0.05, 0.01, 2.0)
    assert sweep.flow_key(runs[0]) == sweep.flow_key(runs[2])   # one spin-up for the three
    assert sweep.mesh_of(runs[1]) == pipe.demo.DEMO_MESH


@pytest.mark.parametrize("spec,message", [
    ({"runs": [{"name": "a", "Stokes": 1}]}, "run a: unknown keys ['Stokes']"),
    ({"runs": [{"name": "a", "row": 99}]}, "run a: row must be one of 1..42 (got 99)"),
    ({"runs": [{"name": "a", "Ad": -1}]}, "run a: Ad must be >= 0"),
    ({"runs": [{"name": "a"}, {"name": "a"}]}, "run a: named twice"),
    ({"scale": {"cells": 3}, "runs": [{"name": "a"}]}, "scale: unknown key 'cells'"),
    ({"runs": []}, "the sweep has no runs"),
    ({"runs": [{"name": "a", "solvers": "quick"}]}, "run a: solvers must be one of"),
])
def test_bad_sweep_entries_are_named(spec, message):
    with pytest.raises(sweep.SweepError, match=message.replace("[", r"\[").replace("]", r"\]").replace("(", r"\(").replace(")", r"\)")):
        sweep.expand(spec)


def test_an_edited_solvers_preset_gives_another_spin_up_and_an_outdated_summary(monkeypatch):
    # "fast" changed its final corrector once (relTol 0.01 -> 0.05 and back): a spin-up or summary made with
    # the preset's old text must not be taken for the new one's.
    run = sweep.expand({"scale": {"mesh": "demo", "tplus": 5}, "runs": [{"name": "a"}]})[0]
    key, summary = sweep.flow_key(run), {"settings": sweep.settings_of(run)}
    assert sweep.differences(summary, run) == []
    text, renumber = sweep.pipe.case.SOLVERS["fast"]
    monkeypatch.setitem(sweep.pipe.case.SOLVERS, "fast", (text.replace("relTol 0.01;", "relTol 0.05;"), renumber))
    assert sweep.flow_key(run) != key and sweep.flow_key(run).startswith(key.split("fast-")[0] + "fast-")
    assert sweep.differences(summary, run) == ["solvers_id"]


@needs_solver
def test_a_run_that_fails_is_recorded_and_the_sweep_goes_on(tmp_path, monkeypatch):
    # A run whose coupled run stops with an error of its own (as an unstable setting would: here
    # LAMMPS is given a plugin path that does not exist, which it only warns about, so that it stops
    # at the pair style) leaves a summary that names LAMMPS's error; the next run still runs, and the
    # table names the failure.
    spec = dict(MICRO, grid={}, runs=[{"name": "bad", "Ad": 0.05}, {"name": "good", "Ad": 0.05}], times=[0.1])
    spec["scale"] = dict(MICRO["scale"], tplus=0.1)
    (tmp_path / "sweep.json").write_text(json.dumps(spec))
    real, prepare, current = sweep.lammps.plugin_path, sweep.prepare, [None]
    monkeypatch.setattr(sweep.lammps, "plugin_path", lambda: "/nonexistent/jkrflow.so" if current[0] == "bad" else real())

    def tracking(out, s, log, *args):   # the run being prepared is the one that runs next
        current[0] = s["name"]
        return prepare(out, s, log, *args)
    monkeypatch.setattr(sweep, "prepare", tracking)
    out = tmp_path / "out"
    assert sweep.main([str(tmp_path / "sweep.json"), "-o", str(out)]) == 0
    bad = json.loads((out / "summaries" / "bad.json").read_text())
    assert "the coupled run failed" in bad["failed"] and "Unrecognized pair style 'jkr/rolling'" in bad["failed"], bad
    assert "stats" in json.loads((out / "summaries" / "good.json").read_text())
    table = (out / "table.md").read_text()
    assert "1 of 2 runs finished, 1 failed" in table and "| bad |" in table and "failed: the coupled run failed" in table


def test_comparison_marks_differences_beyond_one_more_realisation():
    def sm(frac, size, dep, wall):
        return {"headline": [{"t_plus": 25.0, "fraction_in_agglomerates": frac, "mean_size": size,
                              "fraction_deposited": dep}], "wall_s_per_tplus": wall}
    summaries = {"ref": sm(0.10, 2.1, 0.010, 20.0), "s2": sm(0.12, 2.2, 0.012, 21.0), "s3": sm(0.09, 2.0, 0.011, 19.0),
                 "cheap": sm(0.20, 2.15, 0.010, 10.0)}
    runs = [{"name": n} for n in ("ref", "s2", "s3", "cheap", "broken")]
    lines = sweep.compare({"reference": "ref", "seeds": ["ref", "s2", "s3"]}, runs, summaries, {"broken": "why"})
    rows = {l.split(" | ")[0][2:]: l for l in lines if l.startswith("| ")}
    # fractions 0.10, 0.12, 0.09: mean 0.1033, s 0.01528; limit t(0.975, 2) = 4.303 times s sqrt(4/3): 0.0759
    assert "| 0.1033 |" in rows["realisations' mean"] and "| 0.0153 |" in rows["s"] and "| 0.0759 |" in rows["limit"]
    # cheap: +0.0967 beyond it; its mean size 2.15 is +0.05 from 2.1, within 4.303 * 0.1 * 1.155 = 0.497
    assert "+0.0967*" in rows["cheap"] and "+0.05 |" in rows["cheap"] and rows["cheap"].endswith("| 10.0 | 0.50 |")
    assert "-0.0133 |" in rows["s3"] and "failed: why" in rows["broken"]


@pytest.mark.parametrize("code,text,expected", [
    (-9, "", True), (137, "", True), (143, "", True), (1, "ERROR: ... was killed by signal 9 (Killed)", True),
    (1, "mpiexec noticed that process rank 1 ... exited on signal 15 (Terminated).", True),
    (1, "ERROR: ... was killed by signal 11 (Segmentation fault)", False), (1, "ERROR: Lost atoms", False),
    (139, "", False),
])
def test_an_interruption_is_told_from_a_failure(code, text, expected):
    # Killed from outside (SIGKILL, SIGTERM, SIGINT, SIGHUP: an operator, the OOM killer): the sweep
    # stops and resumes the run later; a crash or an error of the run is its result.
    assert sweep.interrupted(code, text) is expected


def test_resume_point_takes_the_latest_restart_file_the_run_reached(tmp_path):
    # A restart file before resume.json's last step (LAMMPS 2025 prints a step's thermo line before
    # it writes that step's restart file); another run's record, or none, starts over; a run at its
    # end is finished.
    s = sweep.expand(dict(MICRO, grid={}, runs=[{"name": "r"}]))[0]
    run = tmp_path / "r"
    p, _ = pipe.case.write_case(run, pipe.case.Groups(**s["groups"]), sweep.mesh_of(s), tplus=s["tplus"],
                                restart_plus=0.05)
    for step in (4000, 8000, 12000):
        (run / f"restart.{step}").write_text("")
    state = {"settings": sweep.settings_of(s), "segments": [{"from_step": 0, "last_step": 11500, "wall_s": 1.0}]}
    (run / "resume.json").write_text(json.dumps(state))
    start = sweep.resume_point(run, s)
    assert start.restart == run / "restart.8000" and start.step == 8000 and not start.finished
    state["segments"][0]["last_step"] = 12000   # the line of the restart step: that file may be cut short
    (run / "resume.json").write_text(json.dumps(state))
    assert sweep.resume_point(run, s).restart == run / "restart.8000"
    state["segments"][0]["last_step"] = 12500
    (run / "resume.json").write_text(json.dumps(state))
    assert sweep.resume_point(run, s).restart == run / "restart.12000"
    assert sweep.thermo_line("8000 0.1 0 0 0 0 0".split(), p) and not sweep.thermo_line("8000 0.2 0 0 0 0 0".split(), p)
    assert not sweep.thermo_line("8100 0.10125 0 0 0 0 0".split(), p)   # not an exchange step
    (run / "resume.json").write_text(json.dumps(dict(state, settings=dict(state["settings"], seed=1))))
    assert sweep.resume_point(run, s) is None
    total = sweep.total_steps(s, p)
    assert total == 16000
    state["segments"][0]["last_step"] = total
    (run / "resume.json").write_text(json.dumps(state))
    assert sweep.resume_point(run, s).restart == run / "restart.12000"   # no pipe.h5: not finished
    (run / "pipe.h5").write_text("")
    assert sweep.resume_point(run, s).finished
