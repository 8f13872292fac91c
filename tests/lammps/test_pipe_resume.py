"""A pipe run continued from its restart file equals the whole run (the settings users run: the
case's own pipe.in, backward, latestTime from the spin-up, PISO, implicit exchange, 2 DEM and 2
CFD ranks), and its pipe.h5 holds each record once with the time going on."""
import json
import os
import pathlib
import shutil

import numpy as np
import pytest

from jkrflow import h5, lammps, sweep

LESDEMFOAM = os.environ.get("JKRFLOW_LESDEMFOAM", "")
needs_solver = pytest.mark.skipif(not os.access(LESDEMFOAM, os.X_OK), reason="lesDemFoam not built")
MICRO = json.loads((pathlib.Path(__file__).resolve().parents[2] / "examples" / "pipe" / "sweeps" / "micro.json").read_text())
FINAL = "\nwrite_dump  all custom final.dump id x y z vx vy vz omegax omegay omegaz modify sort id format float %.17g\n"


def dump(path):
    lines = path.read_text().splitlines()
    start = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS"))) + 1
    return np.array([[float(x) for x in l.split()] for l in lines[start:]])


def coupled(folder, variables):
    cmd = lammps.command("pipe.in", dict({"plugin": lammps.plugin_path(), "solver": LESDEMFOAM}, **variables), nprocs=2)
    out = sweep.subprocess.run(cmd, cwd=folder, env=sweep.env(), capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-2000:]
    return out.stdout


@needs_solver
def test_pipe_run_continued_from_its_restart_equals_the_whole_run(tmp_path):
    spec = dict(MICRO, grid={}, runs=[{"name": "r", "Ad": 0.05}])
    spec["scale"] = dict(MICRO["scale"], dem=2, cfd=2, tplus=0.2)
    s = sweep.expand(spec)[0]
    whole, _, _ = sweep.prepare(tmp_path / "out", s, print, restart_plus=0.05)   # restart files every 8 CFD steps
    split = tmp_path / "split"
    shutil.copytree(whole, split)
    for d in (whole, split):
        (d / "pipe.in").write_text((d / "pipe.in").read_text() + FINAL)
    coupled(whole, {})
    # The first part goes on to t+ = 0.15 (24 exchanges), past the restart file at 0.1 (16) it is
    # continued from, as a run killed after it would (its particles and fluid; pipe.h5 has no
    # record between, test_hdf5 drops records past the restart).
    coupled(split, {"tplus": 0.15})
    assert (split / "restart.8000").exists() and (split / "restart.12000").exists()
    text = coupled(split, {"resume": 8000})
    assert "appending to pipe.h5 from step 8000" in text
    a, b = dump(whole / "final.dump"), dump(split / "final.dump")
    assert np.array_equal(a[:, 0], b[:, 0]) and len(a) == 3000
    # The restart holds the particles exactly and the fluid to 12 digits (writePrecision). Measured:
    # after 16 exchanges (8 000 DEM steps) the particles differ by 2e-10 D in position and 4e-9 U
    # in velocity; the fluid's kinetic energy differs by 6e-11 after the first CFD step and then
    # stays near 1e-10. The same, to the digits shown, with the fluid written to 17 digits: the
    # rounding is not what separates the two, the start state is equal, and the first CFD step
    # after the start differs at the level of the linear solvers' tolerances (not traced further).
    # An identical rerun of the whole run is bitwise equal. Limits: 25 times the measured ones.
    U, D = 75.0, 2.0e-3
    x_err = np.max(np.abs(a[:, 1:4] - b[:, 1:4])) / D
    v_err = np.max(np.abs(a[:, 4:7] - b[:, 4:7])) / U
    print(f"continued against whole: positions {x_err:.2e} D, velocities {v_err:.2e} U")
    assert x_err < 5e-9 and v_err < 1e-7
    ra, rb = h5.load(whole / "pipe.h5"), h5.load(split / "pipe.h5")
    assert rb.stats["step"].tolist() == ra.stats["step"].tolist()
    np.testing.assert_allclose(rb.stats["time"], ra.stats["time"], rtol=1e-12)
    for k in ("n_particles", "n_agglomerates", "n_contacts", "fraction_deposited"):
        assert rb.stats[k].tolist() == ra.stats[k].tolist(), k
