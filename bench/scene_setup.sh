# Sourced by the benchmarks that run on the DEM benchmark scenes (bench/scenes/): finds lmp and
# the plugin, makes a work folder with the scenes' inputs (the stock LAMMPS GRANULAR pair files
# among them) plus the given folder's pair files, and writes the phi1e-2 scene there.
# Sets REPO OUT LMP PLUGIN REPS NSTEPS WORK SCENES.
#   source bench/scene_setup.sh OUT PAIRFILES_DIR
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SCENES=$REPO/bench/scenes
OUT=${1:-}; OUT=${OUT:-$REPO/bench/results}
LMP=${JKRFLOW_LMP:-$REPO/build/deps/lammps-build/lmp}
PLUGIN=${JKRFLOW_PLUGIN:-$REPO/build/jkrflow.so}
REPS=${REPS:-3}; NSTEPS=${NSTEPS:-2000}
export OMP_NUM_THREADS=1
[ -x "$LMP" ] && [ -f "$PLUGIN" ] || { echo "build first (README.md): no $LMP or $PLUGIN" >&2; exit 1; }
WORK=$(mktemp -d); trap 'rm -rf "$WORK"' EXIT
mkdir -p "$OUT" "$WORK/inputs"
cp "$SCENES"/*.lmp "$SCENES/in.lammps" "$WORK/inputs/"
[ "$2" = "$SCENES" ] || cp "$2"/*.lmp "$WORK/inputs/"
/usr/bin/python3 "$SCENES/make_scene.py" phi1e-2 -o "$WORK/phi1e-2.data" >/dev/null
