"""The pipe's LES on 2 CFD ranks is the serial one: the case pipe.case writes (its own schemes:
backward, LUST, WALE, PISO with 2 correctors, the default 'fast' solvers, renumbered mesh,
latestTime), decomposed as pipe.case.decompose does it (the cross-section cut, each periodic pair
on one rank), against the same steps on 1 rank. A decomposition that cuts the periodic pair
(processorCyclic patches, OpenFOAM v1912) differs from serial by 6.6e-3 of the velocity
fluctuations on this mesh after 6 steps (1.3e-2 on the demo mesh, spun up, where it also left a
net continuity error of 6e-7 per step whatever the pressure tolerance; 9.4e-3 on the tiny channel
of test_lesdemfoam.py cut across x, against 2.9e-5 cut across y): such a case must be named in
the solver's log."""
import json
import os
import re
import shutil
import subprocess

import numpy as np
import pytest

from jkrflow import foam, lammps, pipe

LESDEMFOAM = os.environ.get("JKRFLOW_LESDEMFOAM", "")
MESH = pipe.mesh.PipeMesh(n_theta=48, n_r=8, n_x=16, expansion=1.2, length_over_d=2.0)
STEPS = 6


def solve(cfd, n):
    cmd = [LESDEMFOAM, "-case", str(cfd)]
    if n > 1:
        cmd = ["mpiexec", "-n", str(n)] + cmd + ["-parallel"]
    proc = subprocess.run(cmd, capture_output=True, text=True, env=dict(foam.environment(), **lammps.MPI_ENV),
                          timeout=600)
    (cfd / f"log.np{n}").write_text(proc.stdout + proc.stderr)
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-3000:]
    if n > 1:
        foam.run("reconstructPar", cfd, ["-latestTime"], log=cfd / "log.reconstructPar")
    return proc.stdout


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    if not os.access(LESDEMFOAM, os.X_OK):
        pytest.fail(f"lesDemFoam not built (JKRFLOW_LESDEMFOAM={LESDEMFOAM!r})")
    root = tmp_path_factory.mktemp("pipe_parallel")
    g = pipe.case.Groups(eps=0.01, length_over_d=2.0)
    p, _ = pipe.case.write_case(root / "base", g, MESH, ncfd=2, spinup_plus=STEPS / pipe.case.CFD_PER_D_OVER_U,
                                average_plus=0.0)
    pipe.flow.write_initial_field(root / "base")
    assert json.loads((root / "base" / "params.json").read_text())["cfd_solvers"] == "fast"
    return root


def hand_written(n, split):
    """A decomposeParDict as a user might write it: simple, without the periodic constraint."""
    return (pipe.case.foam_header("dictionary", "decomposeParDict") + f"numberOfSubdomains {n};\nmethod simple;\n"
            f"coeffs {{ n ({split[0]} {split[1]} {split[2]}); }}\n")


def run_copy(base, name, n, split=None):
    case = base / name
    shutil.copytree(base / "base", case)
    cfd = case / "cfd"
    if split is None:
        pipe.case.decompose(cfd, n, latest=True)   # as the sweep and the benches call it
    else:
        (cfd / "system" / "decomposeParDict").write_text(hand_written(n, split))
        foam.run("decomposePar", cfd, ["-force"], log=cfd / "log.decomposePar")
    log = solve(cfd, n)
    last = foam.time_folders(cfd)[-1]
    return foam.read_vector_field(last / "U"), log, last.name


@pytest.fixture(scope="module")
def serial(base):
    return run_copy(base, "serial", 1)


def difference(a, b, ref):
    return np.linalg.norm(a - b) / np.linalg.norm(ref - ref.mean(axis=0))


def test_the_decomposition_cuts_the_cross_section_only():
    assert [pipe.case.split(n) for n in (1, 2, 3, 4, 6, 8)] == [(1, 1, 1), (1, 2, 1), (1, 3, 1), (1, 2, 2), (1, 3, 2), (1, 4, 2)]
    with pytest.raises(ValueError, match="ncfd must be >= 1"):
        pipe.case.split(0)


def test_two_ranks_give_the_serial_solution(base, serial):
    serial, log1, t1 = serial
    par, log2, t2 = run_copy(base, "np2", 2)
    assert t1 == t2 and len(re.findall(r"^ExecutionTime", log2, re.M)) == STEPS
    assert foam.processor_cyclic_faces(base / "np2" / "cfd") == 0
    assert "processorCyclic" not in log2
    change = difference(serial, foam.read_vector_field(base / "serial" / "cfd" / "0" / "U"), serial)
    diff = difference(par, serial, serial)
    # The two differ by the linear solvers' tolerances only (GAMG's coarse levels differ by rank):
    # p to relTol 0.05 and 0.01 and U to 1e-6 give 2.5e-5 of the fluctuations here; the cut
    # periodic pair gives 6.6e-3 (test_a_cut_periodic_pair_is_named). 1e-3 sits between, and the
    # flow must have changed (by 0.27 in these steps).
    assert change > 1e-2, change
    assert diff < 1e-3, (diff, change)
    # Global continuity (the net flux out of the periodic domain) at round-off on both, per
    # corrector (the cut pair on the demo mesh: 6e-7).
    for log in (log1, log2):
        glob = [abs(float(x)) for x in re.findall(r"continuity errors : sum local = [^,]+, global = ([0-9.eE+-]+)", log)]
        assert len(glob) == 2 * STEPS and max(glob) < 1e-14, glob


def test_a_cut_periodic_pair_is_named(base, serial):
    cut, log, _ = run_copy(base, "np2_x", 2, split=(2, 1, 1))
    assert foam.processor_cyclic_faces(base / "np2_x" / "cfd") > 0
    assert re.search(r"the decomposition cuts a periodic \(cyclic\) pair: \d+ processorCyclic faces", log), log[-2000:]
    # The premise of the warning, rechecked: cut across the axis, OpenFOAM v1912 is not the serial
    # solver (if a later OpenFOAM is, this fails and the warning and the docs should go).
    assert difference(cut, serial[0], serial[0]) > 1e-3


@pytest.mark.parametrize("ncfd", [3, 8])
def test_no_periodic_pair_is_cut_on_more_ranks(base, ncfd):
    # simple turns its coordinates by 0.001 rad, so a cut of y or z off a grid line (3 or 4 parts)
    # parts some inlet cells from their outlet twins unless the dictionary's preservePatches
    # constraint keeps each pair together (without it: cut faces on this mesh for ncfd 8).
    case = base / f"np{ncfd}"
    shutil.copytree(base / "base", case)
    pipe.case.decompose(case / "cfd", ncfd)
    assert len(list((case / "cfd").glob("processor*"))) == ncfd
    assert foam.processor_cyclic_faces(case / "cfd") == 0
