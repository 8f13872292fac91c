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
ctest --output-on-failure --timeout 900 || status=$?
echo "test.sh: total wall time $(( $(date +%s) - t0 )) s"
exit $status
