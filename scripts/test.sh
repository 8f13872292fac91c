#!/usr/bin/env bash
# The whole test suite: sets up what is missing (scripts/bootstrap.sh), then runs every test under
# CTest (C++ unit tests, coupler tests under MPI, LAMMPS-, OpenFOAM- and Python-level tests).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
t0=$(date +%s)
bash scripts/bootstrap.sh "$BUILD"
cd "$BUILD"
status=0
ctest --output-on-failure --timeout 900 -E '^coupler[.]' || status=$?
# The spawn tests get one retry: Debian 12's Open MPI 4.1.4 with PMIx 4.2 has an upstream,
# load-dependent intermittent hang in MPI_Comm_spawn (openpmix issue 2735). The coupler's watchdog
# turns such a hang into a named error within the start timeout; a test that fails twice fails.
ctest --output-on-failure --timeout 900 -R '^coupler[.]' --repeat until-pass:2 || status=$?
echo "test.sh: total wall time $(( $(date +%s) - t0 )) s"
exit $status
