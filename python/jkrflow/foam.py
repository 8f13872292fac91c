"""Running OpenFOAM tools and reading/writing OpenFOAM ASCII fields (Debian's OpenFOAM v1912)."""
import os
import pathlib
import re
import shlex
import shutil
import subprocess

import numpy as np

BASHRC = os.environ.get("OPENFOAM_BASHRC", "/usr/share/openfoam/etc/bashrc")
REPO = pathlib.Path(__file__).resolve().parents[2]


def check_environment():
    """Raise, naming the fix, if OpenFOAM's environment file is missing."""
    if not os.path.exists(BASHRC):
        raise FileNotFoundError(f"jkrflow: OpenFOAM's environment file {BASHRC} is missing: install OpenFOAM with "
                                "'bash scripts/bootstrap.sh', or set OPENFOAM_BASHRC to your etc/bashrc")


def solver_executable():
    """lesDemFoam: $JKRFLOW_LESDEMFOAM, else this repository's build/bin/lesDemFoam, else the one on
    PATH (build/env.sh puts it there). Raises, saying how to get one, if there is none."""
    path = os.environ.get("JKRFLOW_LESDEMFOAM")
    if path:
        if not os.access(path, os.X_OK):
            raise FileNotFoundError(f"jkrflow: JKRFLOW_LESDEMFOAM={path} is not an executable file")
        return path
    built = REPO / "build" / "bin" / "lesDemFoam"
    if os.access(built, os.X_OK):
        return str(built)
    found = shutil.which("lesDemFoam")
    if found:
        return found
    raise FileNotFoundError(f"jkrflow: no lesDemFoam: not at {built} nor on PATH. Build it with "
                            "'bash scripts/bootstrap.sh' (then '. build/env.sh'), or pass --solver PATH / set "
                            "JKRFLOW_LESDEMFOAM")


def run(tool, case, args=(), log=None, timeout=600, env=None):
    """Run an OpenFOAM tool (a name on OpenFOAM's PATH, or a path) on a case; return its output.

    OpenFOAM's environment is sourced first; a failure raises with the tail of the log.
    """
    check_environment()
    case = pathlib.Path(case)
    if "/" in str(tool) and not os.access(str(tool), os.X_OK):
        raise FileNotFoundError(f"jkrflow: {tool} is not an executable file")
    cmd = " ".join([shlex.quote(str(tool)), "-case", shlex.quote(str(case))] + [shlex.quote(a) for a in args])
    script = f"source {shlex.quote(BASHRC)} >/dev/null 2>&1; {cmd}"
    full_env = dict(os.environ, **(env or {}))
    proc = subprocess.run(["bash", "-c", script], capture_output=True, text=True, timeout=timeout, env=full_env)
    out = proc.stdout + proc.stderr
    if log is not None:
        pathlib.Path(log).write_text(out)
    if proc.returncode == 127 and "command not found" in out:
        raise FileNotFoundError(f"jkrflow: '{tool}' is neither on PATH nor an OpenFOAM tool (after sourcing "
                                f"{BASHRC}); give its path")
    if proc.returncode != 0:
        raise RuntimeError(f"{tool} failed ({proc.returncode}) on {case}:\n{out[-3000:]}")
    return out


def processor_cyclic_faces(case):
    """The faces of processorCyclic patches (a periodic pair cut by the decomposition) in a
    decomposed case's processor*/constant/polyMesh/boundary files."""
    n = 0
    for b in pathlib.Path(case).glob("processor*/constant/polyMesh/boundary"):
        for m in re.finditer(r"type\s+processorCyclic;[^}]*?nFaces\s+(\d+);", b.read_text()):
            n += int(m.group(1))
    return n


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
    check_environment()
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


def read_symm_tensor_field(path):
    """internalField of an ASCII volSymmTensorField file as an (n, 6) array: xx xy xz yy yz zz."""
    n, body = _internal_field(path, "symmTensor")
    return np.array(body.replace("(", " ").replace(")", " ").split(), dtype=float)[: 6 * n].reshape(n, 6)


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
