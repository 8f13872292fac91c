#!/usr/bin/env bash
# The main job: sets up what is missing (scripts/bootstrap.sh), then runs a small coupled turbulent
# pipe case (python/jkrflow/pipe/demo.py): Re = 10 000 in a 2D-long periodic pipe of 67 584 cells,
# 3 000 adhesive spheres (St_e = 1, Ad = 0.05, lambda = 500, e = 0.3, phi = 1e-3), a single-phase
# spin-up to t+ = 8 on 2 CFD ranks, then t+ = 4 of LAMMPS + lesDemFoam with progress (t+, the
# agglomerates, the time left). Writes the case and its figures (agglomerate fraction and size
# against t+, C_r/C, the mean velocity profile) to results/pipe/. Arguments go to jkrflow.pipe.demo
# (e.g. --tplus 10).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/bootstrap.sh build
. build/env.sh      # the tools, OpenFOAM's environment, PYTHONPATH, Open MPI as root
t0=$(date +%s)
rm -rf results/pipe
/usr/bin/python3 -m jkrflow.pipe.demo results/pipe "$@"
echo "demo.sh: the pipe case took $(( $(date +%s) - t0 )) s; figures in results/pipe/"
