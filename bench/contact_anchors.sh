#!/bin/bash
# pair_style jkr/rolling against stock LAMMPS GRANULAR on the DEM anchor scenes of
# the folder ANCHORS (same particles, same materials), 1 MPI rank:
#   bash bench/contact_anchors.sh [OUT]      (env: REPS=3 NSTEPS=2000 SC_NSTEPS=1000)
# Runs the anchors' in.lammps with their pair files (stock jkr + mindlin + rolling sds, stock
# jkr, stock hertz) and with jkrflow's (bench/anchors/), and tabulates the Pair time per
# contact-step (median over REPS) and the ratios to stock. Writes OUT/contact_anchors.md.
set -euo pipefail
source "$(dirname "$0")/anchor_setup.sh" "${1:-}" "$(dirname "$0")/anchors"
SC_NSTEPS=${SC_NSTEPS:-1000}
PY=/usr/bin/python3
$PY "$ANCHORS/gen_scene.py" --layout sc --sc-spacing 0.99 --vrms 0.05 -o "$WORK/sc099.data" >/dev/null

run_case() {  # scene pair nsteps -> prints "pair_seconds contacts"
  local scene=$1 pair=$2 ns=$3 times=()
  for r in $(seq "$REPS"); do
    "$LMP" -nocite -in "$WORK/inputs/in.lammps" -var data "$WORK/$scene.data" -var pair "$pair" \
      -var binsize 0.0 -var nsteps "$ns" -var diag 0 -var dir "$WORK/inputs" -var plugin "$PLUGIN" \
      -log "$WORK/log.$scene.$pair.$r" -screen none
    times+=("$(awk '/^Pair  /{print $3}' "$WORK/log.$scene.$pair.$r")")
  done
  # contacts: mean geometric contact count (r < r_i + r_j, the anchors' definition) over the run,
  # from one untimed diagnostic run (the anchors' diag1.lmp)
  "$LMP" -nocite -in "$WORK/inputs/in.lammps" -var data "$WORK/$scene.data" -var pair "$pair" \
    -var binsize 0.0 -var nsteps "$ns" -var diag 1 -var dir "$WORK/inputs" -var plugin "$PLUGIN" \
    -log "$WORK/diag.$scene.$pair" -screen none
  local contacts
  contacts=$($PY - "$WORK/diag.$scene.$pair" <<'PY'
import sys
vals, col = [], None
for line in open(sys.argv[1], errors="replace"):
    w = line.split()
    if w[:1] == ["Step"] and "v_ncont" in w:
        col = w.index("v_ncont")
        continue
    if col is not None:
        if line.startswith("Loop time"):
            break
        try:
            if int(w[0]) > 0:
                vals.append(float(w[col]))
        except (ValueError, IndexError):
            pass
print(sum(vals) / len(vals) if vals else "")
PY
)
  printf '%s %s\n' "$(printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}')" "$contacts"
}

{
  echo "# pair_style jkr/rolling vs stock GRANULAR on the anchor scenes ($(date -I), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), 1 rank, median of $REPS)"
  echo
  echo "| scene | pair | steps | Pair [s] | contacts | ns per contact-step | vs stock jkr+rolling |"
  echo "|---|---|---|---|---|---|---|"
} > "$OUT/contact_anchors.md"
for scene in sc099 phi1e-2; do
  ns=$NSTEPS; [ "$scene" = sc099 ] && ns=$SC_NSTEPS
  ref=""
  for pair in jkr_roll jkr hertz jkrflow jkrflow_hertz; do
    read -r t c < <(run_case "$scene" "$pair" "$ns")
    [ -n "$c" ] || { echo "no contact count for $scene $pair" >&2; exit 1; }
    per=$($PY -c "print(f'{$t/($c*$ns)*1e9:.1f}')")
    [ "$pair" = jkr_roll ] && ref=$per
    ratio=$($PY -c "print(f'{$per/$ref:.2f}')")
    echo "| $scene | $pair | $ns | $t | $c | $per | $ratio |" | tee -a "$OUT/contact_anchors.md"
  done
done
echo "wrote $OUT/contact_anchors.md"
