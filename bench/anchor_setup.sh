# Sourced by the benchmarks that run on the peer DEM reference scenes (a folder given as ANCHORS,
# holding inputs/ and the pair files of stock LAMMPS GRANULAR): finds lmp
# and the plugin, makes a work folder with the anchors' inputs plus the given folder's pair files,
# and writes the phi1e-2 scene there. Sets REPO ANCHORS OUT LMP PLUGIN REPS NSTEPS WORK.
#   source bench/anchor_setup.sh OUT PAIRFILES_DIR
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ANCHORS=${ANCHORS:-}
[ -d "$ANCHORS/inputs" ] || { echo "set ANCHORS to the folder of the DEM reference scenes (with inputs/)" >&2; exit 1; }
OUT=${1:-}; OUT=${OUT:-$REPO/bench/results}
LMP=${JKRFLOW_LMP:-$REPO/build/deps/lammps-build/lmp}
PLUGIN=${JKRFLOW_PLUGIN:-$REPO/build/jkrflow.so}
REPS=${REPS:-3}; NSTEPS=${NSTEPS:-2000}
export OMP_NUM_THREADS=1
[ -x "$LMP" ] && [ -f "$PLUGIN" ] || { echo "build first (README.md): no $LMP or $PLUGIN" >&2; exit 1; }
WORK=$(mktemp -d); trap 'rm -rf "$WORK"' EXIT
mkdir -p "$OUT" "$WORK/inputs"
cp "$ANCHORS"/inputs/* "$WORK/inputs/"
cp "$2"/*.lmp "$WORK/inputs/"
/usr/bin/python3 "$ANCHORS/gen_scene.py" --phi 1e-2 -o "$WORK/phi1e-2.data" >/dev/null
