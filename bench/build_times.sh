#!/usr/bin/env bash
# Wall time of the README's test command on a fresh build tree, then again with the tree present
# (the cached LAMMPS builds are reused): both stages, LAMMPS 2021 and 2025. Uses a separate build folder so the normal one is untouched.
#   bash bench/build_times.sh [BUILD_DIR]   (default: build-bench, removed first)
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-build-bench}
rm -rf "$B" "$B-lammps2025"
t0=$(date +%s); bash scripts/test.sh "$B" >"$B.first.log" 2>&1; t1=$(date +%s)
bash scripts/test.sh "$B" >"$B.second.log" 2>&1; t2=$(date +%s)
echo "first run (no build tree): $((t1 - t0)) s; second run (cached): $((t2 - t1)) s"
tail -n 4 "$B.second.log"
