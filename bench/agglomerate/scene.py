#!/usr/bin/env python3
"""A periodic cube of N spheres at volume fraction phi, a share of them already in straight
chains (agglomerates of 2..kmax touching spheres, random orientation, one velocity per chain),
the rest single: the state compute agglomerate meets in the paper's runs. Writes a LAMMPS data
file (atom_style sphere: id type diameter density x y z) with Velocities.
   scene.py --n 50000 --phi 1e-3 --in-agg 0.3 -o scene.data"""
import argparse

import numpy as np

p = argparse.ArgumentParser()
p.add_argument("--n", type=int, default=50000)
p.add_argument("--phi", type=float, default=1e-3)
p.add_argument("--d", type=float, default=1e-5)
p.add_argument("--in-agg", type=float, default=0.3, help="share of particles in agglomerates")
p.add_argument("--kmax", type=int, default=8)
p.add_argument("--vrms", type=float, default=0.05)
p.add_argument("--seed", type=int, default=5)
p.add_argument("-o", "--out", required=True)
a = p.parse_args()

rng = np.random.default_rng(a.seed)
L = (a.n * np.pi / 6 * a.d**3 / a.phi) ** (1 / 3)
s = 0.999 * a.d
units = []                      # chains: (centre of first sphere, direction, length)
placed = 0
target = int(a.in_agg * a.n)
while placed < target:
    k = min(int(rng.integers(2, a.kmax + 1)), max(2, target - placed))
    units.append(k)
    placed += k
units += [1] * (a.n - placed)
# Place chains on a coarse grid of cells (one unit per cell) so nothing overlaps.
cell = (a.kmax + 0.5) * a.d     # a chain of kmax spans kmax d
nc = int(L // cell)
if nc**3 < len(units):
    raise SystemExit(f"scene.py: {len(units)} units do not fit {nc}^3 cells; lower phi or kmax")
cells = rng.permutation(nc**3)[:len(units)]
rows, vel = [], []
tag = 0
for k, c in zip(units, cells):
    base = (np.array(np.unravel_index(c, (nc, nc, nc))) + 0.5) * (L / nc)
    u = rng.normal(size=3)
    u /= np.linalg.norm(u)
    v = rng.normal(scale=a.vrms, size=3)
    for m in range(k):
        x = base + (m - (k - 1) / 2) * s * u
        tag += 1
        rows.append(f"{tag} 1 {a.d!r} 2500.0 {x[0]!r} {x[1]!r} {x[2]!r}")
        vel.append(f"{tag} {v[0]!r} {v[1]!r} {v[2]!r} 0 0 0")
with open(a.out, "w") as f:
    f.write(f"bench/agglomerate/scene.py n={a.n} phi={a.phi} in_agg={a.in_agg}\n\n{a.n} atoms\n1 atom types\n\n")
    f.write(f"0 {L!r} xlo xhi\n0 {L!r} ylo yhi\n0 {L!r} zlo zhi\n\nAtoms # sphere\n\n")
    f.write("\n".join(rows) + "\n\nVelocities\n\n" + "\n".join(vel) + "\n")
print(f"{a.n} spheres, box {L:.4g} m, {len([k for k in units if k > 1])} agglomerates holding {placed}")
