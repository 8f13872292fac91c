#!/bin/bash
# Parallel efficiency of the DEM alone on 2 ranks: the dilute benchmark scene (20 000 spheres,
# phi = 1e-2, bench/scenes/) with pair_style jkr/rolling, without and with fix fluid/force
# (all terms, prescribed shear), on 1 and 2 MPI ranks, interleaved:
#   bash bench/dem_ranks.sh [OUT]      (env: REPS=3 NSTEPS=2000)
# Efficiency = T(1 rank) / (2 T(2 ranks)) of the whole loop, with the section split of the
# 2-rank runs (Comm and the imbalance show there). Writes OUT/dem_ranks.md.
set -euo pipefail
source "$(dirname "$0")/scene_setup.sh" "${1:-}" "$(dirname "$0")/fluid"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
median() { sort -g | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }
section() { awk -v s="$1" '$1==s && $2=="|" {print (s=="Other" ? $4 : $5)}' "$2"; }
declare -A loops
for r in $(seq "$REPS"); do
  for v in off all; do
    for np in 1 2; do
      log="$WORK/log.$v.$np.$r"
      mpiexec -np "$np" "$LMP" -nocite -in "$WORK/inputs/in.lammps" -var data "$WORK/phi1e-2.data" -var pair "fluid_$v" \
        -var tol 1e-2 -var binsize 0.0 -var nsteps "$NSTEPS" -var diag 0 -var dir "$WORK/inputs" -var plugin "$PLUGIN" \
        -log "$log" -screen none
      loops[$v.$np]="${loops[$v.$np]:-} $(awk '/^Loop time of/ {print $4}' "$log")"
    done
  done
done
{
  echo "# DEM alone on 1 and 2 ranks, phi1e-2 (20 000 spheres, $NSTEPS steps, median of $REPS interleaved; $(date -I))"
  echo
  echo "| fluid/force | 1 rank [s] | 2 ranks [s] | efficiency | 2 ranks: Pair / Neigh / Comm / Modify / Other [s] |"
  echo "|---|---|---|---|---|"
  for v in off all; do
    t1=$(printf '%s\n' ${loops[$v.1]} | median); t2=$(printf '%s\n' ${loops[$v.2]} | median)
    log="$WORK/log.$v.2.1"
    split=$(for s in Pair Neigh Comm Modify Other; do printf '%s / ' "$(section $s "$log")"; done)
    echo "| $v | $t1 | $t2 | $(/usr/bin/python3 -c "print(f'{$t1/(2*$t2)*100:.0f} %')") | ${split% / } |"
  done
} | tee "$OUT/dem_ranks.md"
