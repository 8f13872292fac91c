"""lmp -in pipe.in from a shell without OpenFOAM's environment (a new user who did not source
OpenFOAM's bashrc): the case's fix cfd/couple sources it for the spawned solver (keyword
environment), so the run works; and a solver that still lacks it dies before it joins MPI, which
ends the run within 10 s with an error that carries the solver's own message, not a 300-s wait."""
import os
import pathlib
import subprocess
import time

import pytest

from jkrflow import lammps, pipe

SOLVER = os.environ.get("JKRFLOW_LESDEMFOAM", "")
pytestmark = pytest.mark.skipif(not SOLVER, reason="JKRFLOW_LESDEMFOAM not set")


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    """A tiny pipe after its spin-up (512 cells, 2 400 particles, 0.05 t+)."""
    out = tmp_path_factory.mktemp("pipe") / "case"
    subprocess.run(["/usr/bin/python3", "-m", "jkrflow.pipe.case", "--row", "8", "--cells", "16", "4", "8",
                    "--length", "2", "--phi", "1e-4", "--spinup", "0.05", "--tplus", "0.02", "-o", str(out)],
                   check=True, capture_output=True)
    pipe.flow.write_initial_field(out)
    pipe.flow.spinup(out, SOLVER)
    return out


def bare_environment():
    """The environment of a login shell that sourced nothing: no WM_*/FOAM_* variables, the
    system's PATH (Open MPI's root permission only: the suite runs as root)."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("WM_", "FOAM_", "MPI_", "PYTHON", "JKRFLOW_", "LD_LIBRARY_PATH"))}
    env["PATH"] = "/usr/local/bin:/usr/bin:/bin"
    env.update(lammps.MPI_ENV)
    return env


def run_pipe(case, *extra, timeout=300):
    t0 = time.time()
    proc = subprocess.run([lammps.lmp_executable(), "-in", "pipe.in", "-var", "tplus", "0.02", *extra], cwd=case,
                          env=bare_environment(), capture_output=True, text=True, timeout=timeout)
    return proc.returncode, proc.stdout + proc.stderr, time.time() - t0


def test_pipe_in_runs_without_openfoams_environment(case):
    assert "WM_PROJECT_DIR" not in bare_environment()
    rc, out, _ = run_pipe(case)
    assert rc == 0, out[-3000:]
    assert "jkrflow coupling: 3 exchanges" in out


def test_a_solver_without_its_environment_ends_the_run_within_10_s_naming_it(case):
    # /dev/null as the environment file: lesDemFoam starts without OpenFOAM's variables and dies
    # before MPI_Init (OpenFOAM finds no etc/controlDict).
    rc, out, secs = run_pipe(case, "-var", "foamenv", "/dev/null", timeout=120)
    assert rc != 0
    assert secs < 10, out[-3000:]
    assert "ended before it joined the run" in out and "exited with status 1" in out
    lines = out[out.find("its last lines on stderr"):]
    assert "Could not find mandatory etc entry" in lines
    assert "environment FILE" in out   # the hint: how to give the solver its environment
