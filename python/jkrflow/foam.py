"""Running OpenFOAM tools and reading/writing OpenFOAM ASCII fields (Debian's OpenFOAM v1912)."""
import os
import pathlib
import re
import shlex
import subprocess

import numpy as np

BASHRC = os.environ.get("OPENFOAM_BASHRC", "/usr/share/openfoam/etc/bashrc")


def run(tool, case, args=(), log=None, timeout=600, env=None):
    """Run an OpenFOAM tool (a name on OpenFOAM's PATH, or a path) on a case; return its output.

    OpenFOAM's environment is sourced first; a failure raises with the tail of the log.
    """
    case = pathlib.Path(case)
    cmd = " ".join([shlex.quote(str(tool)), "-case", shlex.quote(str(case))] + [shlex.quote(a) for a in args])
    script = f"source {shlex.quote(BASHRC)} >/dev/null 2>&1; {cmd}"
    full_env = dict(os.environ, **(env or {}))
    proc = subprocess.run(["bash", "-c", script], capture_output=True, text=True, timeout=timeout, env=full_env)
    out = proc.stdout + proc.stderr
    if log is not None:
        pathlib.Path(log).write_text(out)
    if proc.returncode != 0:
        raise RuntimeError(f"{tool} failed ({proc.returncode}) on {case}:\n{out[-3000:]}")
    return out


def time_folders(folder):
    """The subfolders of `folder` named by a number (an OpenFOAM case's time folders, or a function
    object's postProcessing/<name>/<start time> folders), sorted by that number."""
    def value(d):
        try:
            return float(d.name)
        except ValueError:
            return None
    return sorted((d for d in pathlib.Path(folder).iterdir() if d.is_dir() and value(d) is not None), key=value)


_ENV = None


def environment():
    """OpenFOAM's environment (the variables its bashrc sets), for processes that start OpenFOAM
    programs themselves, e.g. LAMMPS spawning lesDemFoam."""
    global _ENV
    if _ENV is None:
        out = subprocess.run(["bash", "-c", f"source {shlex.quote(BASHRC)} >/dev/null 2>&1; env -0"],
                             capture_output=True, check=True).stdout.decode()
        _ENV = dict(kv.split("=", 1) for kv in out.split("\0") if "=" in kv)
    return dict(_ENV)


def _internal_field(path, kind):
    """The internalField of an ASCII vol<kind>Field file: a nonuniform list, or a uniform value."""
    text = pathlib.Path(path).read_text()
    m = re.search(rf"internalField\s+nonuniform\s+List<{kind}>\s*(\d+)\s*\(", text)
    if m:
        body = text[m.end():]
        return int(m.group(1)), body[: body.find("\n)")]
    m = re.search(r"internalField\s+uniform\s+([^;]+);", text)
    if m:
        return 1, m.group(1)
    raise ValueError(f"{path}: no {kind} internalField")


def read_vector_field(path):
    """internalField of an ASCII volVectorField file as an (n, 3) array (a uniform one: 1 row)."""
    n, body = _internal_field(path, "vector")
    return np.array(body.replace("(", " ").replace(")", " ").split(), dtype=float)[: 3 * n].reshape(n, 3)


def read_scalar_field(path):
    """internalField of an ASCII volScalarField file as an (n,) array (a uniform one: 1 value)."""
    n, body = _internal_field(path, "scalar")
    return np.array(body.split(), dtype=float)[:n]


def write_vector_internal_field(path, values):
    """Replace the internalField of an ASCII volVectorField file by a nonuniform list."""
    path = pathlib.Path(path)
    text = path.read_text()
    rows = "\n".join(f"({v[0]:.17g} {v[1]:.17g} {v[2]:.17g})" for v in values)
    field = f"internalField   nonuniform List<vector>\n{len(values)}\n(\n{rows}\n)\n;"
    new, n = re.subn(r"internalField\s+[^;]*;", lambda _: field, text, count=1)
    if n != 1:
        raise ValueError(f"{path}: no internalField to replace")
    path.write_text(new)


def block_cell_centres(lengths, cells):
    """Cell centres of a uniform single-block blockMesh (x fastest, then y, then z)."""
    (lx, ly, lz), (nx, ny, nz) = lengths, cells
    x = (np.arange(nx) + 0.5) * lx / nx
    y = (np.arange(ny) + 0.5) * ly / ny
    z = (np.arange(nz) + 0.5) * lz / nz
    Z, Y, X = np.meshgrid(z, y, x, indexing="ij")
    return np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])
