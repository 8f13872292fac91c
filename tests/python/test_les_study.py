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
