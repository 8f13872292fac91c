#!/bin/bash
# Cost of fix fluid/force per particle-step on the dilute anchor scene (20 000 spheres, phi = 1e-2,
# the folder ANCHORS), 1 rank, with pair_style jkr/rolling:
#   bash bench/fluid_force.sh [OUT]      (env: REPS=3 NSTEPS=2000)
# Variants (bench/fluid/): no fluid; BSO drag only; all terms (drag, shear and rotational lift,
# torque) in a prescribed shear; all terms with the sample from another fix's per-atom array (the
# coupler's path). The fix's cost is the Modify time above the no-fluid run; the Pair time of the
# same runs is the reference. Writes OUT/fluid_force.md.
set -euo pipefail
source "$(dirname "$0")/anchor_setup.sh" "${1:-}" "$(dirname "$0")/fluid"

median() { sort -g | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }
section() { awk -v s="$1" '$1==s && $2=="|" {print $5}' "$2"; }   # avg column of the timing breakdown

{
  echo "# fix fluid/force on phi1e-2 (20 000 spheres, $NSTEPS steps, 1 rank, median of $REPS; $(date -I))"
  echo
  echo "| variant | Pair [s] | Modify [s] | fix cost [ns/particle-step] | vs Pair |"
  echo "|---|---|---|---|---|"
} > "$OUT/fluid_force.md"
base=""
for v in off drag all src; do
  pairs=(); mods=()
  for r in $(seq "$REPS"); do
    log="$WORK/log.$v.$r"
    "$LMP" -nocite -in "$WORK/inputs/in.lammps" -var data "$WORK/phi1e-2.data" -var pair "fluid_$v" \
      -var binsize 0.0 -var nsteps "$NSTEPS" -var diag 0 -var dir "$WORK/inputs" -var plugin "$PLUGIN" \
      -log "$log" -screen none
    pairs+=("$(section Pair "$log")"); mods+=("$(section Modify "$log")")
  done
  p=$(printf '%s\n' "${pairs[@]}" | median); m=$(printf '%s\n' "${mods[@]}" | median)
  [ "$v" = off ] && base=$m
  cost=$(/usr/bin/python3 -c "print(f'{($m-$base)/(20000*$NSTEPS)*1e9:.1f}')")
  ratio=$(/usr/bin/python3 -c "print(f'{($m-$base)/$p:.2f}')")
  echo "| $v | $p | $m | $cost | $ratio |" | tee -a "$OUT/fluid_force.md"
done
echo "wrote $OUT/fluid_force.md"
