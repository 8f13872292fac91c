#!/bin/bash
# Cost of compute agglomerate on 50 000 spheres at phi = 1e-3 (30 % in chains of 2-8, the rest
# single; bench/agglomerate/scene.py), 1 and 2 ranks:
#   bash bench/agglomerate.sh [OUT]      (env: REPS=3 NSTEPS=10000 N=50000)
# Runs the same DEM steps with no compute, with the compute every step (its cost per call is the
# extra time / steps), every 1000 steps, and writing its statistics to HDF5 every 1000 steps.
# Writes OUT/agglomerate.md.
set -euo pipefail
REPO=$(cd "$(dirname "$0")/.." && pwd)
OUT=${1:-$REPO/bench/results}; mkdir -p "$OUT"
LMP=${JKRFLOW_LMP:-$REPO/build/deps/lammps-build/lmp}
PLUGIN=${JKRFLOW_PLUGIN:-$REPO/build/jkrflow.so}
REPS=${REPS:-3}; NSTEPS=${NSTEPS:-10000}; N=${N:-50000}; NEVERY=1000   # steps of the every-step runs
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
WORK=$(mktemp -d); trap 'rm -rf "$WORK"' EXIT
/usr/bin/python3 "$REPO/bench/agglomerate/scene.py" --n "$N" -o "$WORK/scene.data"

median() { sort -g | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }
loop() { awk '/^Loop time of/ {print $4}' "$1"; }
{
  echo "# compute agglomerate on $N spheres, phi = 1e-3, 30 % in agglomerates ($NSTEPS steps; every-step runs $NEVERY; median of $REPS; $(date -I))"
  echo
  echo "Overhead of a call every 1000 steps: the per-call cost over 1000 DEM steps (model), and the"
  echo "measured difference of whole runs (within the machine's run-to-run noise of a few %)."
  echo
  echo "| ranks | DEM alone [s] | compute every step, $NEVERY steps [s] | per call [ms] | every 1000 steps: model / measured | HDF5 stats every 1000: measured |"
  echo "|---|---|---|---|---|---|"
} > "$OUT/agglomerate.md"
for np in 1 2; do
  declare -A t=() runs=()
  for r in $(seq "$REPS"); do          # modes interleaved, so slow drifts of the machine cancel
    for mode in none every k1000 hdf5; do
      log="$WORK/log.$np.$mode.$r"
      mpiexec -np "$np" --oversubscribe "$LMP" -nocite -in "$REPO/bench/agglomerate/run.lmp" -var plugin "$PLUGIN" \
        -var data "$WORK/scene.data" -var mode "$mode" -var nsteps "$([ $mode = every ] && echo $NEVERY || echo $NSTEPS)" -var work "$WORK" -log "$log" -screen none
      runs[$mode]+="$(loop "$log") "
    done
  done
  for mode in none every k1000 hdf5; do t[$mode]=$(printf '%s\n' ${runs[$mode]} | median); done
  /usr/bin/python3 - "$np" "${t[none]}" "${t[every]}" "${t[k1000]}" "${t[hdf5]}" "$NSTEPS" "$NEVERY" >> "$OUT/agglomerate.md" <<'PY'
import sys
np_, none, every, k1000, hdf5, n, ne = sys.argv[1], *map(float, sys.argv[2:6]), int(sys.argv[6]), int(sys.argv[7])
call = (every - none * ne / n) / ne
print(f"| {np_} | {none:.3f} | {every:.3f} | {call*1e3:.2f} | {call/(1000*none/n)*100:.2f} % / "
      f"{(k1000-none)/none*100:+.1f} % | {(hdf5-none)/none*100:+.1f} % |")
PY
  tail -1 "$OUT/agglomerate.md"
done
grep -h '^JKRFLOW_RESULT' "$WORK"/log.1.every.1 | head -1 >> "$OUT/agglomerate.md" || true
echo "wrote $OUT/agglomerate.md"
