"""LAMMPS-style reference tests of pair_style jkr/rolling and fix wall/jkr, in the manner of
LAMMPS's own unittest/force-styles: each file tests/lammps/reference/*.yaml holds a scene (its
atoms, its commands, the number of steps) and what it gives, the forces, torques, potential
energy and virial stress at `run 0` and after `run_steps` steps of nve/sphere. The test
(test_reference_yaml.py) runs each scene again with newton on and off, splits it by a restart,
checks single() against compute() and the force of every contact against the normal law, and
compares with the file within its `epsilon`.

The reference values are the plugin's own, written by this module from the scene part of a file
(everything above `init_energy`), with the LAMMPS version and the commit that wrote them:

    PYTHONPATH=python /usr/bin/python3 tests/lammps/reference_yaml.py tests/lammps/reference/*.yaml

Write them again only for a change that is meant to change the forces, and say so in the commit.
What anchors them to physics is the static check of each contact against the law
(`normal_force`), which needs no stored value.
"""
import datetime
import math
import pathlib
import re
import subprocess
import sys
import tempfile

import numpy as np
import yaml
from scipy.optimize import brentq

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "python"))
from jkrflow import lammps  # noqa: E402

REFERENCE = pathlib.Path(__file__).resolve().parent / "reference"
# The scene: written by hand. The rest of a file is what the generator writes.
SCENE_KEYS = ("description", "epsilon", "style", "boundary", "box", "ntypes", "timestep", "run_steps",
              "pair_commands", "fix_commands", "atoms")
RESULT_KEYS = ("init_energy", "init_stress", "init_forces", "init_torques",
               "run_energy", "run_stress", "run_forces", "run_torques")


def load(path):
    with open(path) as f:
        return yaml.safe_load(f)


def atoms(ref):
    """Rows of (id, type, diameter, density, x, y, z, vx, vy, vz, wx, wy, wz)."""
    return [[float(w) for w in line.split()] for line in ref["atoms"].strip().splitlines()]


def data_file(ref):
    """The scene as a LAMMPS data file (atom_style sphere), numbers exactly as in the YAML."""
    box = ref["box"].split()
    lines = ["jkrflow reference scene", "", f"{len(atoms(ref))} atoms", f"{ref['ntypes']} atom types", "",
             f"{box[0]} {box[1]} xlo xhi", f"{box[2]} {box[3]} ylo yhi", f"{box[4]} {box[5]} zlo zhi", "",
             "Atoms # sphere", ""]
    rows = [line.split() for line in ref["atoms"].strip().splitlines()]
    lines += [" ".join(r[:7]) for r in rows]
    lines += ["", "Velocities", ""]
    lines += [" ".join([r[0]] + r[7:13]) for r in rows]
    return "\n".join(lines) + "\n"


def setup(ref, newton="on", static=False):
    """Everything before a run: the preamble, the scene, its styles, nve/sphere, the outputs."""
    text = lammps.preamble(boundary=ref["boundary"], newton=newton) + "read_data scene.data\n"
    text += ref["pair_commands"].strip() + "\n"
    text += "neighbor    1.0e-6 bin\nneigh_modify delay 0 every 1 check yes\n"
    text += (ref.get("fix_commands") or "").strip() + "\n"
    if static:
        text += "velocity all set 0.0 0.0 0.0\nset group all omega 0.0 0.0 0.0\n"
    return text + tail(ref)


def tail(ref, timestep=True):
    """The integrator and the outputs; the time step unless it comes from a restart file."""
    return (f"timestep {ref['timestep']!r}\n" if timestep else "") + """fix integrate all nve/sphere
compute press all pressure NULL virial
thermo_style custom step pe c_press[1] c_press[2] c_press[3] c_press[4] c_press[5] c_press[6]
thermo_modify format float %.17g norm no
"""


def force_dump(every):
    return f"""dump f all custom {every} forces.*.txt id fx fy fz tqx tqy tqz
dump_modify f sort id format float %.17g
"""


def read_forces(path):
    """(ids, forces (n x 3), torques (n x 3)) of a dump written by force_dump."""
    rows = []
    lines = path.read_text().splitlines()
    start = lines.index(next(line for line in lines if line.startswith("ITEM: ATOMS"))) + 1
    for line in lines[start:]:
        rows.append([float(w) for w in line.split()])
    a = np.array(rows)
    return a[:, 0].astype(int), a[:, 1:4], a[:, 4:7]


def thermo(output, run=0):
    """(pe, stress (6,)) of each thermo row of a run: {step: (pe, stress)}."""
    return {int(r[0]): (r[1], np.array(r[2:8])) for r in lammps.thermo_rows(output, run)}


def run_scene(ref, workdir, newton="on"):
    """run 0 then run_steps: {'init': (pe, stress, f, tq), 'run': (...)} and the LAMMPS output."""
    workdir = pathlib.Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "scene.data").write_text(data_file(ref))
    n = int(ref["run_steps"])
    text = setup(ref, newton) + f"thermo {n}\n" + force_dump(n) + f"run {n}\n"
    out = lammps.run(text, workdir)
    th = thermo(out)
    res = {}
    for key, step in (("init", 0), ("run", n)):
        _, f, tq = read_forces(workdir / f"forces.{step}.txt")
        res[key] = (th[step][0], th[step][1], f, tq)
    return res, out


def run_split(ref, workdir):
    """The run split in two halves by write_restart/read_restart in a second LAMMPS, and the same
    two halves in one LAMMPS (the reference: a run's setup recomputes the damping forces at the
    full-step velocities, so one unsplit run differs from two halves, in LAMMPS itself), and the
    second half started from write_data's file instead, which keeps no contact history.
    Returns (pe, stress, f, tq) of the restarted run, of the two halves in one LAMMPS, and of the
    run from the data file."""
    workdir = pathlib.Path(workdir)
    (workdir / "one").mkdir(parents=True, exist_ok=True)
    (workdir / "one" / "scene.data").write_text(data_file(ref))
    n = int(ref["run_steps"])
    half = n // 2
    first = (setup(ref) + f"thermo {half}\nrun {half}\nwrite_restart half.restart\nwrite_data half.data\n"
             + force_dump(n) + f"run {half}\n")
    out1 = lammps.run(first, workdir / "one")
    whole = (thermo(out1, 1)[n],) + read_forces(workdir / "one" / f"forces.{n}.txt")[1:]
    (workdir / "two").mkdir(exist_ok=True)
    (workdir / "two" / "half.restart").write_bytes((workdir / "one" / "half.restart").read_bytes())
    second = ("plugin load ${plugin}\nread_restart half.restart\n"
              + "comm_modify vel yes\nneighbor    1.0e-6 bin\nneigh_modify delay 0 every 1 check yes\n"
              + (ref.get("fix_commands") or "").strip() + "\n" + tail(ref, timestep=False)
              + f"thermo {half}\n" + force_dump(n) + f"run {half}\n")
    out2 = lammps.run(second, workdir / "two")
    split = (thermo(out2)[n],) + read_forces(workdir / "two" / f"forces.{n}.txt")[1:]
    # The control: the same state from a data file, which has no contact history
    (workdir / "data").mkdir(exist_ok=True)
    (workdir / "data" / "scene.data").write_bytes((workdir / "one" / "half.data").read_bytes())
    fresh = setup(ref) + f"reset_timestep {half}\nthermo {half}\n" + force_dump(n) + f"run {half}\n"
    out3 = lammps.run(fresh, workdir / "data")
    control = (thermo(out3)[n],) + read_forces(workdir / "data" / f"forces.{n}.txt")[1:]
    return flatten(split), flatten(whole), flatten(control)


def flatten(t):
    (pe, stress), f, tq = t
    return pe, stress, f, tq


# --- the contact laws, independently of the plugin (for the static check) -------------------

def coefficients(ref):
    """{(I, J): {E, nu, e, mu, gamma, hysteresis}} of the pair_coeff lines (wildcards '*' and
    explicit types), the pair style's keywords, and the wall fixes' materials."""
    coeff, style = {}, {}
    ntypes = int(ref["ntypes"])
    for line in ref["pair_commands"].strip().splitlines():
        w = line.split()
        if w[0] == "pair_style":
            style = dict(zip(w[2::2], w[3::2]))
        elif w[0] == "pair_coeff":
            values = {k: v for k, v in zip(w[3::2], w[4::2])}
            for i in types(w[1], ntypes):
                for j in types(w[2], ntypes):
                    coeff[(min(i, j), max(i, j))] = {k: float(v) for k, v in values.items()}
    return coeff, style


def types(word, ntypes):
    return range(1, ntypes + 1) if word == "*" else [int(word)]


def material(coeff, i, j):
    """E*, gamma of the contact of types i and j as the style makes them: an explicit pair_coeff I J
    gives one material for both sides; otherwise E, nu of each type and the geometric mean of gamma."""
    key = (min(i, j), max(i, j))
    if key in coeff:
        a = b = coeff[key]
        gamma = a["gamma"]
    else:
        a, b = coeff[(i, i)], coeff[(j, j)]
        gamma = math.sqrt(a["gamma"] * b["gamma"])
    return 1.0 / ((1 - a["nu"] ** 2) / a["E"] + (1 - b["nu"] ** 2) / b["E"]), gamma


def normal_force(law, delta, R, E, gamma):
    """The elastic normal force at overlap delta > 0 of a contact that has formed, repulsive positive:
    JKR (Johnson, Kendall & Roberts 1971; the paper's eqs. 10-13): the root a of
    delta = a^2/R - 2 sqrt(pi gamma a/E) on the stable branch, F = 4 E a^3/(3R) - 4 sqrt(pi gamma E) a^1.5;
    DMT (Derjaguin, Muller & Toporov 1975): Hertz less 4 pi gamma R; Hertz: 4/3 E sqrt(R) delta^1.5."""
    hertz = 4.0 / 3.0 * E * math.sqrt(R) * delta ** 1.5
    if law == "hertz" or gamma == 0.0:
        return hertz
    if law == "dmt":
        return hertz - 4.0 * math.pi * gamma * R
    c = 2.0 * math.sqrt(math.pi * gamma / E)
    a_min = (R * c / 4.0) ** (2.0 / 3.0)   # the minimum of a^2/R - c sqrt(a): the branches meet there
    a = brentq(lambda a: a * a / R - c * math.sqrt(a) - delta, a_min, 10.0 * (math.sqrt(R * delta) + a_min),
               xtol=1e-30, rtol=1e-15, maxiter=200)
    return 4.0 * E * a ** 3 / (3.0 * R) - 4.0 * math.sqrt(math.pi * gamma * E) * a ** 1.5


def reduced(E, gamma, style):
    """The stiffness reduction of the pair style: E f, gamma f^(2/5)."""
    f = float(style.get("stiffness_reduction", 1.0))
    return E * f, gamma * f ** 0.4


# --- writing a file ---------------------------------------------------------------------------

def block(rows):
    return "! |\n" + "".join("  " + " ".join(rows_fmt(r)) + "\n" for r in rows)


def rows_fmt(r):
    return [str(int(r[0]))] + [f"{x:.17g}" for x in r[1:]]


def per_atom(ids, a):
    return block([[i] + list(v) for i, v in zip(ids, a)])


def lammps_version(output):
    m = re.search(r"LAMMPS \(([^)]*)\)", output)
    return m.group(1) if m else "unknown"


def commit():
    """The code the values come from: git describe of the repository, taken before any file is written."""
    return subprocess.run(["git", "describe", "--always", "--dirty"], cwd=REPO, capture_output=True,
                          text=True).stdout.strip()


def generate(path, code):
    """Run the scene of path (newton on) and write its results into the file (the scene part as it
    is), naming code (commit()) as their source."""
    text = pathlib.Path(path).read_text()
    scene = text.split("\ninit_energy:")[0].rstrip("\n") + "\n"
    ref = yaml.safe_load(scene)
    with tempfile.TemporaryDirectory() as tmp:
        res, out = run_scene(ref, tmp)
        ids = read_forces(pathlib.Path(tmp) / "forces.0.txt")[0]
    head = re.sub(r"^(lammps_version|date_generated|generated_by):.*\n", "", scene, flags=re.M)
    body = (f"lammps_version: {lammps_version(out)}\n"
            f"date_generated: {datetime.date.today().isoformat()}\n"
            f"generated_by: tests/lammps/reference_yaml.py at {code}\n")
    for key in ("init", "run"):
        pe, stress, f, tq = res[key]
        body += f"{key}_energy: {pe:.17g}\n"
        body += f"{key}_stress: ! |\n  " + " ".join(f"{x:.17g}" for x in stress) + "\n"
        body += f"{key}_forces: " + per_atom(ids, f)
        body += f"{key}_torques: " + per_atom(ids, tq)
    pathlib.Path(path).write_text(insert_provenance(head, body))
    return res


def insert_provenance(head, body):
    """The file: '---', the provenance lines, the scene, the results."""
    lines = body.splitlines(keepends=True)
    provenance, results = "".join(lines[:3]), "".join(lines[3:])
    scene = head[4:] if head.startswith("---\n") else head
    return "---\n" + provenance + scene + results


if __name__ == "__main__":
    code = commit()
    for p in sys.argv[1:]:
        generate(p, code)
        print(f"wrote {p}")
