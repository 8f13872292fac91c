#!/bin/bash
# Wall-time split of a coupling step, LAMMPS + lesDemFoam, on a periodic box of 37^3 = 50 653
# cells (2.97 mm, laminar air at 0.1 m/s) with 5 000 and 50 000 spheres of 10 um (singles at 1 mm/s,
# bench/agglomerate/scene.py), 1 DEM rank + 1 CFD rank on these 2 cores:
#   bash bench/coupling.sh [OUT]      (env: NSTEPS=1000 EVERY=100 TERMS=drag|all)
# TERMS=drag (default): BSO drag only, so the solver does not sample the vorticity; TERMS=all: with
# the shear and rotational lift and the torque, which read it.
# Per coupling step: DEM steps, pack/route/unpack (DEM side), locate, alpha_f + source, CFD solve,
# sampling (interpolation), the rest of the DEM side's wait (messages), and each side's idle
# share. Coupling overhead = everything but the DEM steps and the CFD solve. Writes OUT/coupling.md.
set -euo pipefail
REPO=$(cd "$(dirname "$0")/.." && pwd)
OUT=${1:-$REPO/bench/results}; mkdir -p "$OUT"
LMP=${JKRFLOW_LMP:-$REPO/build/deps/lammps-build/lmp}
PLUGIN=${JKRFLOW_PLUGIN:-$REPO/build/jkrflow.so}
SOLVER=${JKRFLOW_LESDEMFOAM:-$REPO/build/bin/lesDemFoam}
NSTEPS=${NSTEPS:-1000}; EVERY=${EVERY:-100}; TERMS=${TERMS:-drag}
case $TERMS in
  drag) terms="lift_shear no lift_rotation no torque no" ;;
  all) terms="lift_shear yes lift_rotation yes torque yes" ;;
  *) echo "TERMS must be drag or all" >&2; exit 1 ;;
esac
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
set +u; source /usr/share/openfoam/etc/bashrc >/dev/null 2>&1; set -u
# The glibc allocator setting measured 1.45-1.85x faster for OpenFOAM here (no mmap, no trim).
export MALLOC_MMAP_MAX_=0 MALLOC_TRIM_THRESHOLD_=17179869184 MALLOC_TOP_PAD_=268435456
WORK=$(mktemp -d); trap 'rm -rf "$WORK"' EXIT

make_case() {   # $1: folder, $2: the scene's box length (the mesh must fill the LAMMPS box)
  cp -r "$REPO/tests/openfoam/periodic_box" "$1"
  sed -i "s/scale 1e-3;/scale $2;/; s/(8 8 8)/(37 37 37)/" "$1/system/blockMeshDict"
  sed -i 's/uniform (1 0 0)/uniform (0.1 0 0)/' "$1/0/U"
  sed -i 's/tolerance 1e-12; relTol 0;/tolerance 1e-8; relTol 0.01;/' "$1/system/fvSolution"
  blockMesh -case "$1" > "$1/blockMesh.log" 2>&1
}
{
  echo "# Coupling step split, $NSTEPS DEM steps, exchange every $EVERY, fluid forces: $TERMS ($(date -I); 1 DEM + 1 CFD rank, 50 653 cells)"
  echo
  echo "| particles | step total [ms] | DEM steps | pack/route/unpack | locate | alpha_f + source | CFD solve | sampling | messages | DEM idle | CFD idle | coupling overhead |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
} > "$OUT/coupling.md"
for n in 5000 50000; do
  /usr/bin/python3 "$REPO/bench/agglomerate/scene.py" --n "$n" --phi "$(/usr/bin/python3 -c "print($n/50000*1e-3)")" \
    --in-agg 0 --kmax 2 --vrms 0.001 -o "$WORK/scene$n.data" > /dev/null
  make_case "$WORK/case$n" "$(awk '/xlo xhi/ {print $2}' "$WORK/scene$n.data")"
  (cd "$WORK" && "$LMP" -nocite -in "$REPO/bench/coupling/run.lmp" -var plugin "$PLUGIN" -var data "$WORK/scene$n.data" \
     -var solver "$SOLVER" -var ncfd 1 -var case "$WORK/case$n" -var every "$EVERY" -var nsteps "$NSTEPS" -var dt 1e-6 -var terms "$terms" \
     -log "$WORK/log$n" -screen none)
  /usr/bin/python3 - "$n" "$WORK/log$n" "$WORK/case$n/jkrflow_timing.dat" >> "$OUT/coupling.md" <<'PY'
import re, sys
n, log, timing = sys.argv[1], open(sys.argv[2]).read(), open(sys.argv[3]).read().split("\n")[1].split()
loop = float(re.search(r"Loop time of ([0-9.eE+-]+)", log).group(1))
r = dict(re.findall(r"^JKRFLOW_RESULT (.*)$", log, re.M)[0].split()[k:k + 2] for k in range(0, 8, 2))
nx, exch, wait, pack = float(r["exchanges"]), float(r["exchange"]), float(r["wait"]), float(r["pack"])
_, cwait, locate, alpha, solve, sample = map(float, timing)
dem = loop - exch
msgs = max(wait - (locate + alpha + solve + sample), 0.0)
over = pack + locate + alpha + sample + msgs
per = lambda t: f"{t / nx * 1e3:.1f}"
print(f"| {n} | {per(loop)} | {per(dem)} | {per(pack)} | {per(locate)} | {per(alpha)} | {per(solve)} | {per(sample)} | "
      f"{per(msgs)} | {wait / loop * 100:.0f} % | {cwait / loop * 100:.0f} % | {over / loop * 100:.1f} % |")
PY
  tail -1 "$OUT/coupling.md"
done
echo "wrote $OUT/coupling.md"
