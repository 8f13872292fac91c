#!/bin/bash
# pair_style jkr/rolling against stock LAMMPS GRANULAR on the DEM benchmark scenes of
# bench/scenes/ (same particles, same materials, in the same run), 1 MPI rank:
#   bash bench/contact_cost.sh [OUT]      (env: REPS=3 NSTEPS=2000 SC_NSTEPS=1000)
# Runs bench/scenes/in.lammps with the stock pair files (jkr + mindlin + rolling sds, jkr,
# hertz) and with jkrflow's, and tabulates the Pair time per
# contact-step (median over REPS) and the ratios to stock. Writes OUT/contact_cost.md.
set -euo pipefail
source "$(dirname "$0")/scene_setup.sh" "${1:-}" "$(dirname "$0")/scenes"
SC_NSTEPS=${SC_NSTEPS:-1000}
PY=/usr/bin/python3
$PY "$SCENES/make_scene.py" sc099 -o "$WORK/sc099.data" >/dev/null

run_case() {  # scene pair nsteps -> prints "pair_seconds contacts"
  local scene=$1 pair=$2 ns=$3 times=()
  for r in $(seq "$REPS"); do
    "$LMP" -nocite -in "$WORK/inputs/in.lammps" -var data "$WORK/$scene.data" -var pair "$pair" \
      -var binsize 0.0 -var nsteps "$ns" -var diag 0 -var dir "$WORK/inputs" -var plugin "$PLUGIN" \
      -log "$WORK/log.$scene.$pair.$r" -screen none
    times+=("$(awk '/^Pair  /{print $3}' "$WORK/log.$scene.$pair.$r")")
  done
  # contacts: mean geometric contact count (r < r_i + r_j) over the run,
  # from one untimed diagnostic run (in.lammps with diag 1)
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
  echo "# pair_style jkr/rolling vs stock GRANULAR on the benchmark scenes ($(date -I), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), 1 rank, median of $REPS)"
  echo
  echo "| scene | pair | steps | Pair [s] | contacts | ns per contact-step | vs stock jkr+rolling |"
  echo "|---|---|---|---|---|---|---|"
} > "$OUT/contact_cost.md"
for scene in sc099 phi1e-2; do
  ns=$NSTEPS; [ "$scene" = sc099 ] && ns=$SC_NSTEPS
  ref=""
  for pair in jkr_roll jkr hertz jkrflow jkrflow_hertz; do
    read -r t c < <(run_case "$scene" "$pair" "$ns")
    [ -n "$c" ] || { echo "no contact count for $scene $pair" >&2; exit 1; }
    per=$($PY -c "print(f'{$t/($c*$ns)*1e9:.1f}')")
    [ "$pair" = jkr_roll ] && ref=$per
    ratio=$($PY -c "print(f'{$per/$ref:.2f}')")
    echo "| $scene | $pair | $ns | $t | $c | $per | $ratio |" | tee -a "$OUT/contact_cost.md"
  done
done
echo "wrote $OUT/contact_cost.md"
