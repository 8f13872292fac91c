"""LAMMPS-style reference tests of pair_style jkr/rolling and fix wall/jkr: one case per file
tests/lammps/reference/*.yaml (see reference_yaml.py for the format and how the values were made).

- run 0 and run_steps steps, newton on and newton off, against the file: within the file's
  epsilon relative to the largest value of each array (LAMMPS's own tests use 5e-14 to 1e-12).
  Newton off sums the same pair forces in another order: measured 1e-13 at run 0 and up to
  1.6e-12 after the 100 steps, so the pair files say 5e-12; the walls' results are identical;
- a run split by write_restart/read_restart against the same two halves in one LAMMPS: the contact
  histories (normal state, tangential and rolling displacements, the wall contacts) come back;
- single() against compute(): with the spheres at rest every contact force is central, so the
  pair/local forces from single() must add up to each atom's force, and their energies to the
  pair energy; moving, the energies still add up (single() leaves the contacts as they are);
- each contact at rest against the normal law computed here (JKR, DMT, Hertz; stiffness
  reduction; the mixing of unlike materials; the wall's effective modulus), to 1e-10 relative
  (the plugin's contact radius is a Newton iterate converged to about 1e-13).
"""
import math
import pathlib

import numpy as np
import pytest

import reference_yaml as ry
from jkrflow import lammps

FILES = sorted(ry.REFERENCE.glob("*.yaml"))
PAIR_FILES = [p for p in FILES if ry.load(p)["style"].startswith("pair")]
WALL_FILES = [p for p in FILES if ry.load(p)["style"].startswith("fix")]


def ids(paths):
    return [p.stem for p in paths]


def per_atom(text):
    a = np.array([[float(w) for w in line.split()] for line in text.strip().splitlines()])
    return a[:, 1:4]


def close(name, got, want, eps):
    """|got - want| <= eps * max|want| (an array's largest entry sets its scale)."""
    got, want = np.asarray(got, float), np.asarray(want, float)
    scale = np.max(np.abs(want)) if np.any(want) else 1.0
    err = np.max(np.abs(got - want)) / scale
    assert err <= eps, f"{name}: largest difference {err:.3g} of the largest value, more than epsilon {eps:g}"


def check_against_file(ref, res):
    eps = float(ref["epsilon"])
    for key in ("init", "run"):
        pe, stress, f, tq = res[key]
        close(f"{key}_energy", pe, ref[f"{key}_energy"], eps)
        close(f"{key}_stress", stress, [float(w) for w in ref[f"{key}_stress"].split()], eps)
        close(f"{key}_forces", f, per_atom(ref[f"{key}_forces"]), eps)
        close(f"{key}_torques", tq, per_atom(ref[f"{key}_torques"]), eps)


@pytest.fixture(scope="module", params=FILES, ids=ids(FILES))
def newton_on(request, tmp_path_factory):
    ref = ry.load(request.param)
    res, out = ry.run_scene(ref, tmp_path_factory.mktemp(request.param.stem + "-on"), newton="on")
    return ref, res, out


def test_file_is_complete(newton_on):
    ref, _, _ = newton_on
    missing = [k for k in ry.SCENE_KEYS + ry.RESULT_KEYS if k not in ref]
    assert not missing, f"keys missing (write the results with reference_yaml.py): {missing}"
    assert len(per_atom(ref["init_forces"])) == len(ry.atoms(ref))


def test_run0_and_run_with_newton_on(newton_on):
    ref, res, _ = newton_on
    check_against_file(ref, res)


def test_the_scene_exercises_the_law(newton_on):
    # The scene is not trivial: its contacts carry force at the start, and the run changes them.
    ref, res, _ = newton_on
    f0, f1 = res["init"][2], res["run"][2]
    assert np.count_nonzero(np.linalg.norm(f0, axis=1)) >= 8
    assert np.max(np.abs(f1 - f0)) > 1e-3 * np.max(np.abs(f0))
    assert np.max(np.abs(res["run"][3])) > 0.0            # friction or rolling made torques


@pytest.mark.parametrize("path", FILES, ids=ids(FILES))
def test_run0_and_run_with_newton_off(path, tmp_path):
    ref = ry.load(path)
    res, _ = ry.run_scene(ref, tmp_path, newton="off")
    check_against_file(ref, res)


@pytest.mark.parametrize("path", FILES, ids=ids(FILES))
def test_restart_continues_the_run(path, tmp_path):
    # Measured identical; 1e-12 leaves room for atoms sorted in another order after read_restart.
    # The control shows that the history matters at the split: the same state from a data file
    # (no tangential or rolling displacements, every contact forming anew) ends elsewhere.
    ref = ry.load(path)
    split, whole, control = ry.run_split(ref, tmp_path)
    for name, a, b in zip(("energy", "stress", "forces", "torques"), split, whole):
        close(f"restart {name}", a, b, 1e-12)
    f_whole, f_control = whole[2], control[2]
    assert np.max(np.abs(f_control - f_whole)) > 1e-3 * np.max(np.abs(f_whole)), "the history made no difference"


# --- single() against compute() and the law: pair styles -------------------------------------

SINGLE = """compute pl all pair/local dist eng fx fy fz p1 p2 p3 p4 p5 p6 p7
compute pid all property/local patom1 patom2
dump pairs all local {every} pairs.*.txt c_pid[1] c_pid[2] c_pl[1] c_pl[2] c_pl[3] c_pl[4] c_pl[5] c_pl[6] c_pl[7] c_pl[8] c_pl[9] c_pl[10] c_pl[11] c_pl[12]
dump_modify pairs format float %.17g
"""
# The columns: 0-1 the two ids, 2 dist, 3 eng, 4-6 fx fy fz, then single()'s svector: 7 elastic
# normal force, 8 total normal force, 9 tangential force, 10 sliding limit, 11 contact radius,
# 12 rolling torque, 13 overlap.
FNE, FN, FT, OVERLAP = 7, 8, 9, 13


def read_pairs(path):
    lines = path.read_text().splitlines()
    start = lines.index(next(line for line in lines if line.startswith("ITEM: ENTRIES"))) + 1
    return np.array([[float(w) for w in line.split()] for line in lines[start:]]).reshape(-1, 14)


def pair_run(ref, workdir, static, steps=0):
    workdir = pathlib.Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "scene.data").write_text(ry.data_file(ref))
    every = max(steps, 1)
    text = (ry.setup(ref, static=static) + f"thermo {every}\n" + ry.force_dump(every)
            + SINGLE.format(every=every) + f"run {steps}\n")
    out = lammps.run(text, workdir)
    ids_, f, tq = ry.read_forces(workdir / f"forces.{steps}.txt")
    return ry.thermo(out)[steps][0], ids_, f, tq, read_pairs(workdir / f"pairs.{steps}.txt")


@pytest.mark.parametrize("path", PAIR_FILES, ids=ids(PAIR_FILES))
def test_single_matches_compute_at_rest(path, tmp_path):
    ref = ry.load(path)
    pe, ids_, f, tq, pairs = pair_run(ref, tmp_path, static=True)
    index = {int(i): k for k, i in enumerate(ids_)}
    touching = pairs[pairs[:, FN] != 0.0]
    assert len(touching) >= 20
    rebuilt = np.zeros_like(f)
    for row in pairs:
        i, j = index[int(row[0])], index[int(row[1])]
        rebuilt[i] += row[4:7]
        rebuilt[j] -= row[4:7]
    close("forces from single()", rebuilt, f, 1e-12)
    assert np.all(tq == 0.0), "spheres at rest with no history carry no torque"
    close("pair energy from single()", pairs[:, 3].sum(), pe, 1e-12)


@pytest.mark.parametrize("path", PAIR_FILES, ids=ids(PAIR_FILES))
def test_single_energies_add_up_while_moving(path, tmp_path):
    ref = ry.load(path)
    pe, _, _, _, pairs = pair_run(ref, tmp_path, static=False, steps=int(ref["run_steps"]))
    assert np.count_nonzero(pairs[:, FT]) >= 10          # tangential forces: the contacts slide
    close("pair energy from single() after the run", pairs[:, 3].sum(), pe, 1e-12)


@pytest.mark.parametrize("path", PAIR_FILES, ids=ids(PAIR_FILES))
def test_each_contact_at_rest_follows_the_normal_law(path, tmp_path):
    ref = ry.load(path)
    _, ids_, _, _, pairs = pair_run(ref, tmp_path, static=True)
    coeff, style = ry.coefficients(ref)
    law = style.get("normal", "jkr")
    rows = {int(r[0]): r for r in ry.atoms(ref)}
    checked = 0
    for row in pairs:
        a, b = rows[int(row[0])], rows[int(row[1])]
        ri, rj = a[2] / 2, b[2] / 2
        delta = ri + rj - row[2]
        assert row[OVERLAP] == pytest.approx(delta, rel=1e-9, abs=1e-20)   # r_i + r_j - dist
        if delta <= 0.0:
            assert row[FNE] == 0.0
            continue
        E, gamma = ry.material(coeff, int(a[1]), int(b[1]))
        E, gamma = ry.reduced(E, gamma, style)
        want = ry.normal_force(law, delta, ri * rj / (ri + rj), E, gamma)
        # Relative to the pull-off force: near the equilibrium overlap the force itself is near 0
        scale = 3.0 * math.pi * gamma * ri * rj / (ri + rj) if gamma > 0 else abs(want)
        assert row[FNE] == pytest.approx(want, rel=1e-10, abs=1e-10 * scale), (law, int(row[0]), int(row[1]))
        assert row[FN] == pytest.approx(row[FNE], rel=1e-14)          # at rest: no damping
        checked += 1
    assert checked >= 20


# --- the wall at rest against the law --------------------------------------------------------

def wall_geometry(command):
    """(normal law's wall material (E or inf, nu, gamma), a function x -> (overlap for radius r,
    unit normal from the wall into the sphere)) of a 'fix ID group wall/jkr ...' line."""
    w = command.split()
    k = next(n for n, word in enumerate(w) if word in ("xplane", "yplane", "zplane", "cylinder"))
    kw = dict(zip(w[4:k:2], w[5:k:2]))
    E = math.inf if kw["E"] == "rigid" else float(kw["E"])
    style, args = w[k], w[k + 1:]
    if style.endswith("plane"):
        d = "xyz".index(style[0])
        lo, hi = args

        def touch(x, r):
            out = []
            if lo != "NULL":
                n = np.zeros(3)
                n[d] = 1.0
                out.append((r - (x[d] - float(lo)), n))
            if hi != "NULL":
                n = np.zeros(3)
                n[d] = -1.0
                out.append((r - (float(hi) - x[d]), n))
            return out
    else:
        axis = "xyz".index(args[0])
        others = [n for n in range(3) if n != axis]
        c = np.zeros(3)
        c[others[0]], c[others[1]] = float(args[1]), float(args[2])
        radius = float(args[3])

        def touch(x, r):
            d = np.array(x, float) - c
            d[axis] = 0.0
            rho = np.linalg.norm(d)
            return [(r - (radius - rho), -d / rho)]
    return (E, float(kw["nu"]), float(kw["gamma"])), touch


@pytest.mark.parametrize("path", WALL_FILES, ids=ids(WALL_FILES))
def test_each_wall_contact_at_rest_follows_the_normal_law(path, tmp_path):
    ref = ry.load(path)
    (tmp_path / "scene.data").write_text(ry.data_file(ref))
    lammps.run(ry.setup(ref, static=True) + "thermo 1\n" + ry.force_dump(1) + "run 0\n", tmp_path)
    ids_, f, tq = ry.read_forces(tmp_path / "forces.0.txt")
    coeff, style = ry.coefficients(ref)
    walls = [line for line in ref["fix_commands"].strip().splitlines() if " wall/jkr " in line]
    rows = {int(r[0]): r for r in ry.atoms(ref)}
    assert np.all(tq == 0.0)
    touching = 0
    for i, force in zip(ids_, f):
        a = rows[int(i)]
        r, want, scale = a[2] / 2, np.zeros(3), 0.0
        for command in walls:
            (Ew, nuw, gamma), touch = wall_geometry(command)
            m = coeff[(int(a[1]), int(a[1]))]
            E = 1.0 / ((1 - m["nu"] ** 2) / m["E"] + (0.0 if math.isinf(Ew) else (1 - nuw ** 2) / Ew))
            E, gamma = ry.reduced(E, gamma, style)
            for delta, n in touch(a[4:7], r):
                if delta > 0.0:
                    want += ry.normal_force(style.get("normal", "jkr"), delta, r, E, gamma) * n
                    scale = max(scale, 3.0 * math.pi * gamma * r)
                    touching += 1
        if np.any(want):
            err = np.max(np.abs(force - want))
            assert err <= 1e-10 * max(np.max(np.abs(want)), scale), f"wall force on atom {int(i)}: {force} for {want}"
        else:
            assert np.all(force == 0.0), f"atom {int(i)} touches no wall but feels {force}"
    assert touching >= 6
