#!/bin/bash
# Cost of fix fluid/force per particle-step on the dilute benchmark scene (20 000 spheres, phi = 1e-2,
# bench/scenes/), 1 rank, with pair_style jkr/rolling, beside the whole dry step of stock LAMMPS
# (granular jkr + rolling sds, no fluid) in the same run:
#   bash bench/fluid_force.sh [OUT]      (env: REPS=3 NSTEPS=2000 TOLS="0 1e-3 1e-2" NTAU=1)
# Variants (bench/fluid/): no fluid; BSO drag only; all terms (drag, shear and rotational lift,
# torque) in a prescribed shear; all terms with the sample from another fix's per-atom array (the
# coupler's path), at each coeff_tol of TOLS (0 = the fits evaluated every step). The fix's cost is
# the Modify time above the no-fluid run. The repetitions are interleaved (every variant once per
# round) so that drifts of a shared machine fall on all of them alike. Then the error of each
# coeff_tol against coeff_tol 0 (bench/fluid/trajectory.lmp: the main job's particles in its pipe
# profile over NTAU particle response times): fluid force, velocity, spin and position at the end.
# Writes OUT/fluid_force.md.
set -euo pipefail
source "$(dirname "$0")/scene_setup.sh" "${1:-}" "$(dirname "$0")/fluid"
TOLS=${TOLS:-0 1e-3 1e-2}; NTAU=${NTAU:-1}

median() { sort -g | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }
section() { awk -v s="$1" '$1==s && $2=="|" {print $5}' "$2"; }   # avg column of the timing breakdown
loop() { awk '/^Loop time of/ {print $4}' "$1"; }

variants="stock off drag"
for t in $TOLS; do variants="$variants all@$t src@$t"; done
declare -A pairs mods loops
for r in $(seq "$REPS"); do
  for v in $variants; do
    name=${v%@*}; tol=${v#*@}; [ "$tol" = "$v" ] && tol=0
    pair=fluid_$name; [ "$name" = stock ] && pair=jkr_roll
    log="$WORK/log.$v.$r"
    "$LMP" -nocite -in "$WORK/inputs/in.lammps" -var data "$WORK/phi1e-2.data" -var pair "$pair" -var tol "$tol" \
      -var binsize 0.0 -var nsteps "$NSTEPS" -var diag 0 -var dir "$WORK/inputs" -var plugin "$PLUGIN" \
      -log "$log" -screen none
    pairs[$v]="${pairs[$v]:-} $(section Pair "$log")"; mods[$v]="${mods[$v]:-} $(section Modify "$log")"
    loops[$v]="${loops[$v]:-} $(loop "$log")"
  done
done
med() { printf '%s\n' $1 | median; }
stock=$(/usr/bin/python3 -c "print($(med "${loops[stock]}")/(20000*$NSTEPS)*1e9)")
base=$(med "${mods[off]}")
{
  echo "# fix fluid/force on phi1e-2 (20 000 spheres, $NSTEPS steps, 1 rank, median of $REPS interleaved; $(date -I))"
  echo
  printf 'Stock dry step (granular jkr + rolling sds, no fluid, whole loop): %.1f ns per particle-step.\n\n' "$stock"
  echo "| variant | coeff_tol | Pair [s] | Modify [s] | fix cost [ns/particle-step] | vs stock dry step |"
  echo "|---|---|---|---|---|---|"
} > "$OUT/fluid_force.md"
for v in $variants; do
  [ "$v" = stock ] && continue
  name=${v%@*}; tol=${v#*@}; [ "$tol" = "$v" ] && tol=-
  p=$(med "${pairs[$v]}"); m=$(med "${mods[$v]}")
  cost=$(/usr/bin/python3 -c "print(f'{($m-$base)/(20000*$NSTEPS)*1e9:.1f}')")
  ratio=$(/usr/bin/python3 -c "print(f'{$cost/$stock:.2f}')")
  echo "| $name | $tol | $p | $m | $cost | $ratio |" | tee -a "$OUT/fluid_force.md"
done

{
  echo
  echo "Error against coeff_tol 0 after $NTAU tau_p (bench/fluid/trajectory.lmp: 2 000 particles, $(/usr/bin/python3 -c "print(round($NTAU*80000))") steps; share = particle-steps that recomputed the coefficients):"
  echo
  echo "| coeff_tol | share | max abs(dF)/abs(F) | rms abs(dF)/abs(F) | max abs(dv)/abs(v) | max abs(domega)/abs(omega) | max abs(dx)/d_p |"
  echo "|---|---|---|---|---|---|---|"
} >> "$OUT/fluid_force.md"
for t in 0 $TOLS; do
  [ -f "$WORK/traj.$t" ] && continue
  "$LMP" -nocite -in "$REPO/bench/fluid/trajectory.lmp" -var plugin "$PLUGIN" -var tol "$t" -var ntau "$NTAU" \
    -var out "$WORK/traj.$t" -log "$WORK/traj.$t.log" -screen none
done
for t in $TOLS; do
  [ "$t" = 0 ] && continue
  /usr/bin/python3 - "$WORK/traj.0" "$WORK/traj.$t" "$WORK/traj.$t.log" "$t" <<'PY' | tee -a "$OUT/fluid_force.md"
import re, sys
import numpy as np
ref, run = (np.loadtxt(f, skiprows=9) for f in sys.argv[1:3])
share = float(re.findall(r"^\s*\d+\s+([0-9.eE+-]+)\s*$", open(sys.argv[3]).read(), re.M)[-1])
mag = lambda a: np.linalg.norm(a, axis=1)
dF = mag(run[:, 10:13] - ref[:, 10:13]) / mag(ref[:, 10:13])
dv = mag(run[:, 4:7] - ref[:, 4:7]) / mag(ref[:, 4:7])
dw = mag(run[:, 7:10] - ref[:, 7:10]) / mag(ref[:, 7:10])
dx = mag(run[:, 1:4] - ref[:, 1:4]) / 2e-5
print(f"| {sys.argv[4]} | {share:.3f} | {dF.max():.1e} | {np.sqrt((dF ** 2).mean()):.1e} | {dv.max():.1e} | {dw.max():.1e} | {dx.max():.1e} |")
PY
done
echo "wrote $OUT/fluid_force.md"
