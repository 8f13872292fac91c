#!/usr/bin/env bash
# The main job: sets up what is missing, then runs LAMMPS with the jkrflow plugin on a sweep of
# head-on collisions of two adhesive 10 um spheres and compares the restitution coefficient with JKR
# theory (the sticking velocity v_s and e = sqrt(1 - v_s^2/v0^2)). Writes the table and figure to
# results/collision/. Then the dry agglomeration example (examples/agglomeration): its HDF5 run file
# and the paper-style agglomerate figures in results/agglomeration/. (The coupled turbulent pipe
# case takes this place once it exists.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/bootstrap.sh build
export JKRFLOW_LMP=$PWD/build/deps/lammps-build/lmp JKRFLOW_PLUGIN=$PWD/build/jkrflow.so
PYTHONPATH=$PWD/python /usr/bin/python3 -m jkrflow.collision --out results/collision "$@"
mkdir -p results/agglomeration
(cd results/agglomeration && "$JKRFLOW_LMP" -in ../../examples/agglomeration/agglomeration.in -var plugin "$JKRFLOW_PLUGIN" \
   -log log.lammps -screen none)
PYTHONPATH=$PWD/python /usr/bin/python3 -m jkrflow.plot results/agglomeration
