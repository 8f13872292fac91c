#!/bin/bash
# Writes the restart files of fix fluid/force's two earlier per-atom layouts that
# test_fluid_force.py reads (fluid_force_layout1.restart, fluid_force_layout2.restart), each with
# the plugin of the last commit that wrote that layout, built against this build's LAMMPS:
#   layout 1 (F, T, k and the interval sums; no kept coefficients): commit 9d7624f
#   layout 2 (the kept coefficients without their window's bounds): commit d3a6420
# The files are committed; run this only to remake them (it needs git history and a built tree):
#   tests/lammps/data/make_old_restarts.sh [BUILD_DIR]    (default build)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(git -C "$here" rev-parse --show-toplevel)
build=$(cd "${1:-$repo/build}" && pwd)
lmp=$(. "$build/env.sh" >/dev/null && echo "$JKRFLOW_LMP")
lammps_src=$(sed -n "s/^LAMMPS_SOURCE_DIR:[A-Z]*=//p" "$build/CMakeCache.txt")
[ -x "$lmp" ] && [ -d "$lammps_src" ] || { echo "make_old_restarts.sh: no LAMMPS in $build/CMakeCache.txt" >&2; exit 1; }
version=$(sed -n 's/.*-DJKRFLOW_LAMMPS_VERSION=\([0-9]*\).*/\1/p' "$build/lammps-plugin/CMakeFiles/jkrflow.dir/flags.make" | head -1)
work=$(mktemp -d)
trap 'git -C "$repo" worktree remove --force "$work/src" 2>/dev/null || true; rm -rf "$work"' EXIT

# The scene: one sphere in a shear flow, 200 steps with the shear lift on, then write_restart.
scene() {
  cat <<EOF
plugin load $1
units       si
atom_style  sphere
atom_modify map array
boundary    f f f
region      box block -1 1 -1 1 -1 1
create_box  1 box
create_atoms 1 single 0.0 0.0 0.0
set         type 1 diameter 1e-5
set         type 1 density 2500.0
set         atom 1 vx -0.12
set         atom 1 omega 100.0 0.0 0.0
timestep    $(/usr/bin/python3 -c 'print(repr(2500.0 * 1e-10 / (18 * 1.8e-5) / 10000))')
fix         integrate all nve/sphere
fix         ff all fluid/force rho 1.2 mu 1.8e-5 drag stokes lift_shear yes $2 field shear 1000 0.0
run         200
write_restart $3
EOF
}

for spec in "1 9d7624f" "2 d3a6420"; do
  set -- $spec
  layout=$1 commit=$2
  rm -rf "$work/src" "$work/obj"
  git -C "$repo" worktree add --detach -q "$work/src" "$commit"
  mkdir -p "$work/obj"
  objs=()
  for f in "$work"/src/lammps-plugin/{jkrflow_plugin,pair_jkr_rolling,fix_wall_jkr,fix_fluid_force,compute_agglomerate,fix_cfd_couple,material_input}.cpp \
           "$work"/src/cfd-coupler/src/*.cpp; do
    o="$work/obj/$(basename "$f" .cpp).o"
    mpicxx -std=gnu++17 -O1 -fPIC -DLAMMPS_EXCEPTIONS -DLAMMPS_SMALLBIG -DJKRFLOW_LAMMPS_VERSION="$version" \
      -DJKRFLOW_VERSION=\"old\" -DJKRFLOW_LAUNCHER_PATH=\"/nonexistent\" \
      -I"$lammps_src" -I"$work/src/lammps-plugin" -I"$work/src/cfd-coupler/include" -c "$f" -o "$o"
    objs+=("$o")
  done
  mpicxx -shared -o "$work/old.so" "${objs[@]}" -lpthread
  # coeff_tol came with layout 2
  keyword=$([ "$layout" = 2 ] && echo "coeff_tol 0" || echo "")
  (cd "$work" && scene "$work/old.so" "$keyword" "$here/fluid_force_layout$layout.restart" > in.lmp &&
   OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "$lmp" -in in.lmp -log none -echo none > log.$layout) ||
    { cat "$work/log.$layout" >&2; exit 1; }
  echo "make_old_restarts.sh: layout $layout ($commit): $here/fluid_force_layout$layout.restart"
  git -C "$repo" worktree remove --force "$work/src"
done
