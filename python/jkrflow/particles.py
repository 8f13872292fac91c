"""Initial particles of a pipe case: random positions inside a periodic pipe, none overlapping
another (periodic images along the axis included) or the wall, at rest (the paper's §3.3), and
the LAMMPS data file that holds them."""
import math
import pathlib

import numpy as np


def random_in_pipe(n, d, R, L, seed=2018, gap=0.05):
    """n centres (n, 3) of spheres of diameter d in the pipe 0 <= x < L, y^2 + z^2 <= R^2 (axis x,
    periodic in x), with every centre-to-centre distance >= (1 + gap) d and every sphere at least
    gap d/2 clear of the wall. Random sequential addition with a grid of cell size >= (1 + gap) d:
    raises ValueError if the pipe cannot hold them (beyond ~30 % volume fraction)."""
    dmin = (1 + gap) * d
    rmax = R - (1 + gap) * d / 2
    if rmax <= 0:
        raise ValueError(f"spheres of diameter {d} do not fit in a pipe of radius {R}")
    nx = max(int(L // dmin), 1)
    h = L / nx                                     # axial cell: divides L, for the periodic wrap
    nyz = max(int(2 * rmax // dmin), 1)
    hyz = 2 * rmax / nyz
    grid = {}
    rng = np.random.default_rng(seed)
    out = np.empty((n, 3))
    placed, tries = 0, 0
    while placed < n:
        tries += 1
        if tries > 200 * n + 10000:
            raise ValueError(f"placed only {placed} of {n} spheres (the pipe is too full)")
        r = rmax * math.sqrt(rng.random())
        t = 2 * math.pi * rng.random()
        p = (L * rng.random(), r * math.cos(t), r * math.sin(t))
        i = min(int(p[0] / h), nx - 1)
        j = min(int((p[1] + rmax) / hyz), nyz - 1)
        k = min(int((p[2] + rmax) / hyz), nyz - 1)
        ok = True
        for di in (-1, 0, 1):
            ii = (i + di) % nx
            shift = L if i + di >= nx else (-L if i + di < 0 else 0.0)
            for dj in (-1, 0, 1):
                for dk in (-1, 0, 1):
                    for q in grid.get((ii, j + dj, k + dk), ()):
                        x = out[q]
                        if (x[0] + shift - p[0]) ** 2 + (x[1] - p[1]) ** 2 + (x[2] - p[2]) ** 2 < dmin * dmin:
                            ok = False
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if not ok:
                break
        if ok:
            out[placed] = p
            grid.setdefault((i, j, k), []).append(placed)
            placed += 1
    return out


def min_distance(x, L):
    """Smallest centre-to-centre distance among x (n, 3), periodic in x with period L (a check)."""
    best = math.inf
    order = np.argsort(x[:, 0])
    xs = x[order]
    ext = np.vstack([xs, xs + [L, 0, 0]])
    for a in range(len(xs)):
        b = a + 1
        while b < len(ext) and ext[b, 0] - xs[a, 0] < best:
            best = min(best, float(np.linalg.norm(ext[b] - xs[a])))
            b += 1
    return best


def write_data(path, x, d, rho, box):
    """A LAMMPS data file (atom_style sphere) of spheres at x, diameter d, density rho, at rest.
    box: ((xlo, xhi), (ylo, yhi), (zlo, zhi))."""
    lines = ["LAMMPS data file: jkrflow pipe case, spheres at rest", "", f"{len(x)} atoms", "1 atom types", ""]
    lines += [f"{lo!r} {hi!r} {a}lo {a}hi" for (lo, hi), a in zip(box, "xyz")]
    lines += ["", "Atoms # sphere", ""]
    lines += [f"{k + 1} 1 {d!r} {rho!r} {p[0]!r} {p[1]!r} {p[2]!r}" for k, p in enumerate(x)]
    pathlib.Path(path).write_text("\n".join(lines) + "\n")
