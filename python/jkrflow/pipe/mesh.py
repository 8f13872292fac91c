"""The O-grid mesh of a periodic pipe (the paper's Fig. 2) as an OpenFOAM blockMeshDict.

Five blocks: a square core (N_theta/4 x N_theta/4 cells, corners at `core` R, sides bulging
outward by `bulge`) and four outer blocks (N_theta/4 tangential x N_r radial), graded so that cells
shrink by `expansion` per cell toward the wall. The pipe runs along x from 0 to L, centred on
y = z = 0; patches: `wall` (wall), `inlet`/`outlet` (a cyclic pair). Counts follow the paper's
Table 1: N_theta cells around the circumference, N_r across the outer blocks, N_x along the axis;
the mesh has N_x (N_theta^2/16 + N_theta N_r) cells.

    /usr/bin/python3 -m jkrflow.pipe.mesh --preset m60k --D 0.002 -o CASE/system/blockMeshDict
"""
import argparse
import dataclasses
import math
import pathlib

from jkrflow import pipe


@dataclasses.dataclass(frozen=True)
class PipeMesh:
    n_theta: int           # cells around the circumference (a multiple of 4)
    n_r: int               # radial cells of the outer blocks
    n_x: int               # axial cells
    length_over_d: float = 4.0
    expansion: float = 1.2  # cell-to-cell size ratio of the radial grading (> 1: finer at the wall)
    core: float = 0.55      # the core square's corners at this fraction of R
    bulge: float = 1.1      # the core sides' midpoints pushed out by this factor

    def __post_init__(self):
        if self.n_theta < 8 or self.n_theta % 4:
            raise ValueError(f"n_theta must be a multiple of 4 and >= 8 (got {self.n_theta})")
        for name in ("n_r", "n_x"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1 (got {getattr(self, name)})")
        if not 0 < self.core < 1 / self.bulge:
            raise ValueError(f"core must lie in (0, 1/bulge) (got {self.core})")
        if self.expansion < 1:
            raise ValueError(f"expansion must be >= 1 (cells shrink toward the wall; got {self.expansion})")
        if self.length_over_d <= 0:
            raise ValueError(f"length_over_d must be > 0 (got {self.length_over_d})")

    @property
    def cells(self):
        return self.n_x * (self.n_theta**2 // 16 + self.n_theta * self.n_r)

    def wall_cell(self, D):
        """Radial size of the wall cells along the outer blocks' centre lines (the thickest)."""
        R = D / 2
        span = R - self.bulge * self.core * R * math.cos(math.pi / 4)
        q, n = self.expansion, self.n_r
        return span / n if q == 1 else span * (q - 1) / (q**n - 1)   # sizes wall * q^k from the wall

    def resolution(self, D, re_tau):
        """Wall units (+) of the cells next to the wall: radial, circumferential, axial."""
        plus = 2 * re_tau / D   # 1/(nu/u_tau)
        return {"dr_wall+": self.wall_cell(D) * plus, "dtheta+": math.pi * D / self.n_theta * plus,
                "dx+": self.length_over_d * D / self.n_x * plus}


# The paper's Table 1 (with a radial grading for a wall cell of about one wall unit at Re = 10^4),
# and meshes small enough for this 2-core machine (2.4-3.0 us per cell-step measured here).
PRESETS = {
    "coarse": PipeMesh(160, 90, 160, expansion=1.03),
    "medium": PipeMesh(200, 110, 200, expansion=1.019),
    "fine": PipeMesh(240, 140, 240, expansion=1.012),
    "m20k": PipeMesh(32, 8, 64),
    "m60k": PipeMesh(48, 12, 84),
    "m150k": PipeMesh(64, 16, 120),
    # pipe.case's default: the finest L/D = 4 mesh the LES study measured (bench/les_study, case
    # m177k_LUST_WALE_L4: Re_tau 14 % below the pipe DNS; no affordable mesh met the 5 % target)
    "m177k": PipeMesh(96, 16, 84),
}


def _v(p):
    return f"({p[0]:.17g} {p[1]:.17g} {p[2]:.17g})"


def block_mesh_dict(mesh, D):
    """The blockMeshDict text of `mesh` for a pipe of diameter D (coordinates in metres): its
    template, templates/system/blockMeshDict, filled."""
    R, L = D / 2, mesh.length_over_d * D
    rc = mesh.core * R
    angle = [math.pi / 4 + k * math.pi / 2 for k in range(4)]
    verts = []
    for x in (0.0, L):
        verts += [(x, rc * math.cos(a), rc * math.sin(a)) for a in angle]   # core corners 0..3
        verts += [(x, R * math.cos(a), R * math.sin(a)) for a in angle]     # on the wall 4..7
    n4 = mesh.n_theta // 4
    grading = mesh.expansion ** -(mesh.n_r - 1)   # last (wall) cell / first cell
    c = lambda k, p=0: k % 4 + 8 * p             # noqa: E731
    w = lambda k, p=0: 4 + k % 4 + 8 * p         # noqa: E731
    # Right-handed hexes: (y, z) counter-clockwise, x the third direction.
    blocks = [f"hex (0 1 2 3 8 9 10 11) ({n4} {n4} {mesh.n_x}) simpleGrading (1 1 1)"]
    for k in range(4):
        blocks.append(f"hex ({c(k)} {w(k)} {w(k + 1)} {c(k + 1)} {c(k, 1)} {w(k, 1)} {w(k + 1, 1)} {c(k + 1, 1)}) "
                      f"({mesh.n_r} {n4} {mesh.n_x}) simpleGrading ({grading:.17g} 1 1)")
    edges = []
    bmid = mesh.bulge * rc * math.cos(math.pi / 4)
    for p, x in enumerate((0.0, L)):
        for k in range(4):
            a = angle[k] + math.pi / 4
            edges.append(f"arc {w(k, p)} {w(k + 1, p)} {_v((x, R * math.cos(a), R * math.sin(a)))}")
            edges.append(f"arc {c(k, p)} {c(k + 1, p)} {_v((x, bmid * math.cos(a), bmid * math.sin(a)))}")
    wall = [f"({w(k)} {w(k + 1)} {w(k + 1, 1)} {w(k, 1)})" for k in range(4)]
    inlet = ["(0 3 2 1)"] + [f"({c(k)} {c(k + 1)} {w(k + 1)} {w(k)})" for k in range(4)]
    outlet = ["(8 9 10 11)"] + [f"({c(k, 1)} {w(k, 1)} {w(k + 1, 1)} {c(k + 1, 1)})" for k in range(4)]
    nl = "\n    "
    return pipe.template("system/blockMeshDict", D=repr(D), L=repr(L), n_theta=mesh.n_theta, n_r=mesh.n_r,
                         n_x=mesh.n_x, cells=mesh.cells, expansion=mesh.expansion,
                         vertices=nl.join(_v(p) for p in verts), blocks=nl.join(blocks), edges=nl.join(edges),
                         wall=" ".join(wall), inlet=" ".join(inlet), outlet=" ".join(outlet))


def mesh_from_args(args):
    """A PipeMesh from --preset and/or --cells N_theta N_r N_x, --expansion, --length."""
    base = PRESETS[args.preset] if args.preset else None
    if args.cells:
        nt, nr, nx = args.cells
        base = PipeMesh(nt, nr, nx, **({} if base is None else {"expansion": base.expansion}))
    if base is None:
        raise SystemExit("give --preset or --cells")
    changes = {k: v for k, v in (("expansion", args.expansion), ("length_over_d", args.length)) if v is not None}
    return dataclasses.replace(base, **changes)


def add_mesh_arguments(parser):
    parser.add_argument("--preset", choices=sorted(PRESETS), help="a named mesh (Table 1 or small)")
    parser.add_argument("--cells", type=int, nargs=3, metavar=("N_THETA", "N_R", "N_X"))
    parser.add_argument("--expansion", type=float, help="radial cell-to-cell ratio toward the wall")
    parser.add_argument("--length", type=float, help="L/D (default 4)")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_mesh_arguments(ap)
    ap.add_argument("--D", type=float, required=True, help="pipe diameter (m)")
    ap.add_argument("-o", "--output", required=True, help="the blockMeshDict to write")
    args = ap.parse_args(argv)
    mesh = mesh_from_args(args)
    out = pathlib.Path(args.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(block_mesh_dict(mesh, args.D))
    print(f"{out}: {mesh.cells} cells")


if __name__ == "__main__":
    main()
