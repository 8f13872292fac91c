"""A periodic box of 343 adhesive, damped, frictional spheres between two wall/jkr planes: the same
contacts and energies on 1 and 2 MPI ranks, and across write_restart/read_restart (contact
history of the pair style and of the wall fix included)."""
import pytest

from jkrflow import lammps

SETUP = lammps.preamble(boundary="p p f") + """lattice     sc 1.2e-5 origin 0.5 0.5 0.5
region      box block 0 7 0 7 0 7
create_box  1 box
create_atoms 1 box
set         type 1 diameter 1.0e-5
set         type 1 density 2500
velocity    all create 1.0e11 4928459 loop geom
pair_style  jkr/rolling
pair_coeff  * * E 2.0e8 nu 0.3 e 0.5 mu 0.3 gamma 0.01 hysteresis 0.5
"""

MODEL = """
neighbor    1.0e-6 bin
neigh_modify delay 0
fix         wall all wall/jkr E rigid nu 0.3 e 0.5 mu 0.3 gamma 0.01 hysteresis 0.5 zplane 0.0 8.4e-5
fix_modify  wall energy yes
fix         integrate all nve/sphere
timestep    1.0e-9
compute     rke all erotate/sphere
compute     pl all pair/local p1 p5
compute     pid all property/local patom1 patom2
thermo_style custom step ke c_rke pe f_wall
thermo_modify format float %.15g
thermo      500
"""

FINISH = """
run         ${nsteps}
dump        contacts all local 1 contacts.txt c_pid[1] c_pid[2] c_pl[2]
dump_modify contacts format float %.15g
run         0 post no
print "JKRFLOW_RESULT ke $(ke:%.15g) rke $(c_rke:%.15g) pe $(pe:%.15g) wall $(f_wall:%.15g)"
"""


def contacts(path):
    out = set()
    for line in (path / "contacts.txt").read_text().splitlines():
        w = line.split()
        if len(w) == 3 and not line.startswith("ITEM") and w[0].isdigit() and float(w[2]) > 0.0:
            out.add(tuple(sorted((int(w[0]), int(w[1])))))
    return out


def run(tmp_path, name, text, nprocs=1, nsteps=4000):
    out = lammps.run(text, tmp_path / name, dict(nsteps=nsteps), nprocs=nprocs)
    return lammps.results(out), contacts(tmp_path / name)


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    return run(tmp_path_factory.mktemp("serial"), "np1", SETUP + MODEL + FINISH)


def test_scene_has_contacts_in_tension_and_with_the_walls(serial):
    res, pairs = serial
    assert len(pairs) > 20
    assert res["wall"] != 0.0


def test_two_ranks_give_the_same_contacts_and_energies(tmp_path, serial):
    # Same collisions, summed in another order: the energies agree to 1e-9 relative (round-off
    # grows through a few collisions per sphere), and the set of contacts is the same.
    res1, pairs1 = serial
    res2, pairs2 = run(tmp_path, "np2", SETUP + MODEL + FINISH, nprocs=2)
    for key in ("ke", "rke", "pe", "wall"):
        assert res2[key] == pytest.approx(res1[key], rel=1e-9, abs=0), key
    assert pairs2 == pairs1


def test_restart_split_matches_unsplit_run(tmp_path):
    # 2000 steps, write_restart, then a new LAMMPS reads it and runs 2000 more: the history (which
    # contacts hold in tension, tangential and rolling displacements, the wall contacts) comes
    # back, so the result matches 'run 2000' twice in one LAMMPS (1e-9 relative: atoms are
    # re-sorted; measured: identical). The reference is split too: a run's setup recomputes the
    # velocity-dependent (damping) forces at the full-step velocity, which changes the next half
    # kick, so one 4000-step run differs from two 2000-step runs (here by 6e-6 in ke) in LAMMPS
    # itself, with or without a restart.
    res1, pairs1 = run(tmp_path, "ref", SETUP + MODEL + "run 2000\n" + FINISH, nsteps=2000)
    first = SETUP + MODEL + "run 2000\nwrite_restart state.restart\n"
    lammps.run(first, tmp_path / "split", {})
    second = "plugin load ${plugin}\nread_restart state.restart\n" + MODEL + FINISH
    out = lammps.run(second, tmp_path / "split", dict(nsteps=2000))
    res2 = lammps.results(out)
    for key in ("ke", "rke", "pe", "wall"):
        assert res2[key] == pytest.approx(res1[key], rel=1e-9, abs=0), key
    assert contacts(tmp_path / "split") == pairs1
