#!/usr/bin/env python3
"""Writes the DEM benchmark scenes as LAMMPS data files (atom_style sphere), deterministically.

  dilute  N spheres of one size at volume fraction phi in a periodic cube: positions drawn at
          random and redrawn until no two centres are closer than d (1 + gap) (periodic minimum
          image), so the scene starts without a contact; Gaussian velocities with zero mean,
          scaled to the rms speed vrms; no spin.
  lattice n^3 spheres on a simple cubic lattice of spacing s d: with s < 1 every sphere overlaps
          its 6 neighbours from the first step (the contact-dense case that measures the cost of
          a contact); velocities as above.

The defaults are the scenes the benchmark tables name: phi1e-2 (20 000 spheres of d = 10 um,
rho = 2500 kg/m^3, phi = 1e-2, 0.5 m/s rms) and sc099 (27^3 spheres at 0.99 d, 0.05 m/s rms).

  /usr/bin/python3 bench/scenes/make_scene.py phi1e-2 -o phi1e-2.data
  /usr/bin/python3 bench/scenes/make_scene.py dilute --phi 1e-3 -o phi1e-3.data
  /usr/bin/python3 bench/scenes/make_scene.py sc099 -o sc099.data
"""
import argparse
import math
import sys

import numpy as np
from scipy.spatial import cKDTree

PRESETS = {
    "phi1e-2": dict(layout="dilute", phi=1e-2, vrms=0.5),
    "sc099": dict(layout="lattice", spacing=0.99, vrms=0.05),
}


def dilute_positions(rng, n, d, phi, gap):
    """n centres in a periodic cube of volume fraction phi, none closer than d (1 + gap)."""
    L = (n * math.pi * d**3 / (6.0 * phi)) ** (1.0 / 3.0)
    dmin = d * (1.0 + gap)
    if phi > 0.3:
        sys.exit(f"make_scene: phi = {phi} is too dense for random placement without overlaps (at most 0.3)")
    x = rng.random((n, 3)) * L
    for _ in range(1000):
        pairs = cKDTree(x, boxsize=L).query_pairs(dmin, output_type="ndarray")
        if len(pairs) == 0:
            return x, L
        redraw = np.unique(pairs[:, 1])          # keep the first sphere of each close pair
        x[redraw] = rng.random((len(redraw), 3)) * L
    sys.exit(f"make_scene: no overlap-free placement found at phi = {phi}")


def lattice_positions(nside, d, spacing):
    s = spacing * d
    i = (np.arange(nside) + 0.5) * s
    x = np.stack(np.meshgrid(i, i, i, indexing="ij"), axis=-1).reshape(-1, 3)
    return x, nside * s


def velocities(rng, n, vrms):
    v = rng.normal(size=(n, 3))
    v -= v.mean(axis=0)
    return v * (vrms / math.sqrt((v**2).sum(axis=1).mean()))


def write_data(path, x, v, L, d, rho, title):
    n = len(x)
    with open(path, "w") as f:
        f.write(f"{title}\n\n{n} atoms\n1 atom types\n\n")
        for ax in "xyz":
            f.write(f"0.0 {L:.10e} {ax}lo {ax}hi\n")
        f.write("\nAtoms # sphere\n\n")
        for i, p in enumerate(x, 1):
            f.write(f"{i} 1 {d:g} {rho:g} {p[0]:.10e} {p[1]:.10e} {p[2]:.10e}\n")
        f.write("\nVelocities\n\n")
        for i, u in enumerate(v, 1):
            f.write(f"{i} {u[0]:.8e} {u[1]:.8e} {u[2]:.8e} 0 0 0\n")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scene", choices=["dilute", "lattice", *PRESETS], help="a layout, or a named scene")
    ap.add_argument("-o", "--out", required=True)
    ap.add_argument("--n", type=int, default=20000, help="spheres (lattice: rounded to a cube)")
    ap.add_argument("--d", type=float, default=1e-5, help="diameter (m)")
    ap.add_argument("--rho", type=float, default=2500.0, help="density (kg/m^3)")
    ap.add_argument("--phi", type=float, help="volume fraction (dilute)")
    ap.add_argument("--spacing", type=float, help="lattice spacing / d (lattice)")
    ap.add_argument("--vrms", type=float, help="rms speed (m/s); default 0.5 (dilute) or 0.05 (lattice)")
    ap.add_argument("--gap", type=float, default=0.01, help="smallest surface gap / d (dilute)")
    ap.add_argument("--seed", type=int, default=2018)
    a = ap.parse_args(argv)
    opts = dict(PRESETS.get(a.scene, {"layout": a.scene}))
    for k in ("phi", "spacing", "vrms"):
        if getattr(a, k) is not None:
            opts[k] = getattr(a, k)
    rng = np.random.default_rng(a.seed)
    if opts["layout"] == "dilute":
        if "phi" not in opts:
            ap.error("dilute needs --phi")
        if not 0 < opts["phi"]:
            ap.error("--phi must be > 0")
        x, L = dilute_positions(rng, a.n, a.d, opts["phi"], a.gap)
        phi = opts["phi"]
    else:
        spacing = opts.get("spacing", 0.99)
        if not spacing > 0:
            ap.error("--spacing must be > 0")
        x, L = lattice_positions(round(a.n ** (1.0 / 3.0)), a.d, spacing)
        phi = len(x) * math.pi * a.d**3 / (6.0 * L**3)
    v = velocities(rng, len(x), opts.get("vrms", 0.5 if opts["layout"] == "dilute" else 0.05))
    write_data(a.out, x, v, L, a.d, a.rho,
               f"jkrflow bench scene {a.scene}: {len(x)} spheres, d = {a.d:g} m, phi = {phi:.4g}, seed {a.seed}")
    print(f"{a.out}: {len(x)} spheres, phi = {phi:.4g}, box {L:.6e} m ({L / a.d:.1f} d)")


if __name__ == "__main__":
    main()
