#!/usr/bin/env bash
# Set up everything on a fresh Debian 12 machine, or check it is all there: Debian packages,
# Debian's LAMMPS and OpenFOAM sources, LAMMPS with PLUGIN + GRANULAR (built once, cached in the
# build tree), the jkrflow plugin, the coupler and lesDemFoam.
#   scripts/bootstrap.sh [BUILD_DIR]      (default: build)
# Extra CMake options go in JKRFLOW_CMAKE_ARGS, e.g. "-D JKRFLOW_LAMMPS=2025" (Debian 13's LAMMPS 4 Feb 2025,
# in a build tree of its own) or "-D LAMMPS_SOURCE_DIR=... -D LAMMPS_EXECUTABLE=..." (your own LAMMPS).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}

t0=$(date +%s)
bash scripts/install-deps.sh
# shellcheck disable=SC2086
mkdir -p "$BUILD"
cmake -S . -B "$BUILD" -D CMAKE_BUILD_TYPE=Release ${JKRFLOW_CMAKE_ARGS:-} >"$BUILD/configure.log" 2>&1 || {
  cat "$BUILD/configure.log"; echo "bootstrap: CMake configure failed (log above)" >&2; exit 1; }
grep -E "^-- jkrflow:" "$BUILD/configure.log" || true
cmake --build "$BUILD" -j"$(nproc)"
echo "bootstrap: ready in $(( $(date +%s) - t0 )) s (build tree: $BUILD; for your own runs: source $BUILD/env.sh)"
