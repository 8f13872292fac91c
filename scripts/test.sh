#!/usr/bin/env bash
# The whole test suite, on both supported LAMMPS versions. Each stage sets up what is missing
# (scripts/bootstrap.sh: a LAMMPS is built once per build tree and cached there), then runs under CTest.
#   1. BUILD (default: build), LAMMPS 29 Sep 2021 (Debian 12's): every test (C++ unit tests,
#      coupler tests under MPI, LAMMPS-, OpenFOAM- and Python-level tests).
#   2. BUILD-lammps2025, LAMMPS 4 Feb 2025 (Debian 13's): the plugin built against it and the
#      LAMMPS-level tests (lammps.*, the coupled ones with the solver of stage 1).
#   scripts/test.sh [BUILD]
# JKRFLOW_TEST_LAMMPS=2021 or 2025 runs one stage only. JKRFLOW_CMAKE_ARGS go to stage 1.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
STAGES=${JKRFLOW_TEST_LAMMPS:-2021 2025}
t0=$(date +%s)
status=0

for stage in $STAGES; do
  case $stage in
  2021)
    bash scripts/bootstrap.sh "$BUILD"
    (
      cd "$BUILD"
      rc=0
      ctest --output-on-failure --timeout 900 -E '^coupler[.]' || rc=$?
      # The spawn tests get one retry: Debian 12's Open MPI 4.1.4 with PMIx 4.2 has an upstream,
      # load-dependent intermittent hang in MPI_Comm_spawn (openpmix issue 2735). The coupler's
      # watchdog turns such a hang into a named error within the start timeout; a test that fails
      # twice fails.
      ctest --output-on-failure --timeout 900 -R '^coupler[.]' --repeat until-pass:2 || rc=$?
      exit $rc
    ) || status=1
    echo "test.sh: LAMMPS 2021 stage done at $(( $(date +%s) - t0 )) s"
    ;;
  2025)
    solver=$(cd "$BUILD" 2>/dev/null && pwd)/bin/lesDemFoam
    args="-D JKRFLOW_LAMMPS=2025 -D JKRFLOW_BUILD_OPENFOAM=OFF"
    if [ -x "$solver" ]; then args="$args -D JKRFLOW_LESDEMFOAM=$solver"
    else echo "test.sh: no $solver (stage 2021 builds it): the coupled tests are left out on LAMMPS 2025"; fi
    JKRFLOW_CMAKE_ARGS="$args" bash scripts/bootstrap.sh "$BUILD-lammps2025"
    (cd "$BUILD-lammps2025" && ctest --output-on-failure --timeout 900 -R '^lammps[.]') || status=1
    echo "test.sh: LAMMPS 2025 stage done at $(( $(date +%s) - t0 )) s"
    ;;
  *) echo "test.sh: JKRFLOW_TEST_LAMMPS='$STAGES': each stage is 2021 or 2025" >&2; exit 2 ;;
  esac
done
echo "test.sh: total wall time $(( $(date +%s) - t0 )) s"
exit $status
