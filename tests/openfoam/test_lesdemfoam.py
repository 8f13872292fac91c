"""lesDemFoam on a tiny periodic LES channel (384 cells, WALE, meanVelocityForce), against Debian's
own pimpleFoam on the same case: the two must agree (same algorithm, same libraries, same flags:
such a rebuild was found bit-identical), the flow must stay divergence-free to the
solver tolerance, and the forcing must hold the bulk velocity."""
import os
import re
import shutil

import numpy as np
import pytest

from jkrflow import foam

CASE = os.path.join(os.path.dirname(__file__), "tiny_channel")
LESDEMFOAM = os.environ.get("JKRFLOW_LESDEMFOAM", "")


def prepare(dst):
    shutil.copytree(CASE, dst)
    foam.run("blockMesh", dst)
    # Laminar profile plus a deterministic perturbation, so the LES model and all terms are exercised.
    c = foam.block_cell_centres((4, 2, 2), (8, 8, 6))
    rng = np.random.default_rng(12345)
    u = np.zeros_like(c)
    u[:, 0] = 1.5 * c[:, 1] * (2 - c[:, 1])
    u += 0.2 * rng.standard_normal(c.shape)
    foam.write_vector_internal_field(os.path.join(dst, "0", "U"), u)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    if not os.access(LESDEMFOAM, os.X_OK):
        pytest.fail(f"lesDemFoam not built (JKRFLOW_LESDEMFOAM={LESDEMFOAM!r})")
    root = tmp_path_factory.mktemp("tiny_channel")
    out = {}
    for name, solver in (("lesDemFoam", LESDEMFOAM), ("pimpleFoam", "pimpleFoam")):
        case = str(root / name)
        prepare(case)
        log = foam.run(solver, case, log=os.path.join(case, "log"))
        out[name] = (case, log)
    return out


def test_runs_to_end(runs):
    _, log = runs["lesDemFoam"]
    assert "Selecting LES turbulence model WALE" in log
    assert re.search(r"^End\s*$", log, re.M)


def test_agrees_with_debian_pimpleFoam(runs):
    a = foam.read_vector_field(os.path.join(runs["lesDemFoam"][0], "0.4", "U"))
    b = foam.read_vector_field(os.path.join(runs["pimpleFoam"][0], "0.4", "U"))
    assert a.shape == (384, 3)
    # Round-off tolerance: 1e-12 of the velocity scale (bit-identity is what a rebuild of pimpleFoam gave).
    assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(b))


def test_divergence_free_to_solver_tolerance(runs):
    _, log = runs["lesDemFoam"]
    local = [float(x) for x in re.findall(r"continuity errors : sum local = ([0-9.eE+-]+)", log)]
    assert len(local) == 20 * 2   # 20 steps x 2 pressure correctors
    # pFinal tolerance 1e-10 on the residual; the continuity error (|div U| dt, volume-weighted) stays below it.
    assert max(local[1::2]) < 1e-10


def test_mean_velocity_force_holds_bulk_velocity(runs):
    _, log = runs["lesDemFoam"]
    ubar = [float(x) for x in re.findall(r"uncorrected Ubar = ([0-9.eE+-]+)", log)]
    assert len(ubar) >= 20
    # meanVelocityForce corrects to Ubar = 1 each step; the uncorrected value drifts by the step's loss only.
    assert abs(ubar[-1] - 1.0) < 1e-5
    u = foam.read_vector_field(os.path.join(runs["lesDemFoam"][0], "0.4", "U"))
    assert np.mean(u[:, 0]) == pytest.approx(1.0, abs=1e-8)   # uniform cells: volume mean = mean
