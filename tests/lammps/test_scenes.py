"""LAMMPS-level tests of pair jkr/rolling and fix wall/jkr on small scenes: walls, energy in stiff
and extreme cases, 1 vs 2 MPI ranks, restart (JKR, Thornton, Krijt laws)."""
import math

import pytest

from jkrflow import lammps, theory

HEAD = lammps.preamble(boundary=None) + """
neighbor    1.0e-6 bin
neigh_modify delay 0
"""

WALL = HEAD + """
boundary    f f f
region      box block -6e-5 6e-5 -6e-5 6e-5 -6e-5 6e-5
create_box  1 box
create_atoms 1 single ${x} ${y} ${z}
set         type 1 diameter 1.0e-5
set         type 1 density 2500
set         atom 1 vx ${vx} vy ${vy} vz ${vz}
pair_style  jkr/rolling
pair_coeff  * * E 2.0e8 nu 0.0 e ${e} mu 0.3 gamma ${gamma} hysteresis 0.5
fix         wall all wall/jkr E rigid nu 0.0 e ${e} mu 0.3 gamma ${gamma} hysteresis 0.5 ${wall}
fix         integrate all nve/sphere
timestep    1.0e-9
thermo      1000
run         ${nsteps}
print "JKRFLOW_RESULT vx $(vx[1]) vy $(vy[1]) vz $(vz[1]) x $(x[1]) y $(y[1]) z $(z[1])"
"""


def wall_impact(tmp_path, wall, pos, vel, e=1.0, gamma=0.0, nsteps=3000):
    out = lammps.run(WALL, tmp_path, dict(wall=wall, x=pos[0], y=pos[1], z=pos[2], vx=vel[0], vy=vel[1],
                                          vz=vel[2], e=e, gamma=gamma, nsteps=nsteps))
    return lammps.results(out)


@pytest.mark.parametrize("e_in", [0.3, 0.7, 0.95])
def test_plane_wall_restitution_equals_input(tmp_path, e_in):
    # gamma = 0, a sphere falling onto zplane 0 at 0.1 m/s: rebound at e (1 %, the issue's).
    r = wall_impact(tmp_path, "zplane 0.0 NULL", (0, 0, 5.002e-6), (0, 0, -0.1), e=e_in)
    assert r["vz"] / 0.1 == pytest.approx(e_in, rel=0.01, abs=0)


@pytest.mark.parametrize("e_in", [0.3, 0.7, 0.95])
def test_cylinder_wall_restitution_equals_input(tmp_path, e_in):
    # The inside of a cylinder along x of radius 50 um: a sphere moving radially outward (along
    # y and z at 45 degrees) rebounds radially at e (1 %); the wall's R is the sphere's radius.
    s = (50e-6 - 5.002e-6) / math.sqrt(2.0)
    v = 0.1 / math.sqrt(2.0)
    r = wall_impact(tmp_path, "cylinder x 0.0 0.0 5.0e-5", (0, s, s), (0, v, v), e=e_in)
    assert r["vy"] == pytest.approx(-e_in * v, rel=0.01, abs=0)
    assert r["vz"] == pytest.approx(-e_in * v, rel=0.01, abs=0)
    assert r["vx"] == 0.0


def test_adhesive_wall_holds_a_slow_sphere_and_releases_a_fast_one(tmp_path):
    # JKR against a rigid plane: R = r = 5 um, E* = 2e8 Pa, m* = m; v_s from the same theory as
    # between spheres (sqrt(2W/m*)): a sphere at 0.8 v_s stays held, at 2 v_s it leaves with
    # e = sqrt(1 - v_s^2/v0^2) (1 %).
    m = theory.sphere_mass(1e-5, 2500.0)
    v_s = theory.sticking_velocity(5e-6, 2e8, 0.01, m)
    slow = wall_impact(tmp_path / "slow", "zplane 0.0 NULL", (0, 0, 5.002e-6), (0, 0, -0.8 * v_s), gamma=0.01, nsteps=8000)
    assert slow["z"] < 5e-6 + theory.jkr_scales(5e-6, 2e8, 0.01)[2]
    fast = wall_impact(tmp_path / "fast", "zplane 0.0 NULL", (0, 0, 5.002e-6), (0, 0, -2 * v_s), gamma=0.01, nsteps=8000)
    assert fast["vz"] / (2 * v_s) == pytest.approx(theory.undamped_restitution(2 * v_s, v_s), rel=0.01, abs=0)


def test_atom_beyond_the_wall_is_an_error_naming_it(tmp_path):
    with pytest.raises(RuntimeError, match="atom 1 has its centre on or beyond the wall"):
        wall_impact(tmp_path, "zplane 0.0 NULL", (0, 0, -1e-6), (0, 0, 0), nsteps=10)


ENERGY = HEAD + """
boundary    f f f
region      box block -5e-5 5e-5 -2e-5 2e-5 -2e-5 2e-5
create_box  1 box
create_atoms 1 single -5.001e-6 0 0
create_atoms 1 single 5.001e-6 1e-6 0
set         type 1 diameter 1.0e-5
set         type 1 density 2500
variable    vh equal 0.5*${v0}
set         atom 1 vx ${vh}
variable    mvh equal -${vh}
set         atom 2 vx ${mvh}
pair_style  jkr/rolling
pair_coeff  * * E ${E} nu 0.0 e 1.0 mu 0.3 gamma ${gamma} hysteresis 0.5
fix         integrate all nve/sphere
timestep    ${dt}
compute     rke all erotate/sphere
thermo_style custom step ke c_rke pe
thermo_modify format float %.15g
thermo      ${every}
run         ${nsteps}
"""


def energies(output):
    rows = []
    on = False
    for line in output.splitlines():
        w = line.split()
        if w[:4] == ["Step", "KinEng", "c_rke", "PotEng"]:
            on = True
            continue
        if on and len(w) == 4:
            try:
                rows.append((int(w[0]), float(w[1]) + float(w[2]) + float(w[3])))
            except ValueError:
                on = False
        elif on:
            on = False
    return rows


@pytest.mark.parametrize("Ad", [0.0, 0.064, 0.64])
@pytest.mark.parametrize("ratio", [0.5, 2.0])
def test_real_stiffness_and_extreme_adhesion_gain_no_energy(tmp_path, Ad, ratio):
    # lambda = E/(rho U^2) = 5e5 (real stiffness, U = 1 m/s, rho = 2500: E = 1.25e9 Pa) with
    # Ad = gamma/(rho U^2 d) = 0, 0.064, 0.64 (paper §2.4), undamped, slightly oblique (friction and
    # rolling act), time step t_c/100. Whether the pair sticks (0.5 v_s) or rebounds (2 v_s; 0.25 and
    # 0.5 m/s without adhesion): kinetic + rotational + stored contact energy never rises above its
    # start by more than 0.5 % (velocity Verlet's O((pi/100)^2) swing, and the stored energy of the
    # Mindlin spring, 8Ga|xi|^2/2 at fixed xi, is not a potential: it rises with a while loading; the
    # largest swing measured is 0.18 %), and is at most its start (1e-6) once a rebounded pair is apart.
    E = 5e5 * 2500.0
    gamma = Ad * 2500.0 * 1e-5
    R, Eeff = 2.5e-6, E / 2.0
    meff = theory.sphere_mass(1e-5, 2500.0) / 2.0
    if gamma > 0:
        v_s = theory.sticking_velocity(R, Eeff, gamma, meff)
        v0 = ratio * v_s
        Fc, a0, dC = theory.jkr_scales(R, Eeff, gamma)
        t_stuck = math.pi * math.sqrt(meff / (1.8 * Fc / (6 ** (1 / 3) * dC)))
        t_c = min(theory.hertz_collision_time(R, Eeff, meff, max(v0, v_s)), t_stuck)
    else:
        v0 = 0.25 * ratio
        t_c = theory.hertz_collision_time(R, Eeff, meff, v0)
    dt = t_c / 100
    nsteps = int(round((2e-9 / v0 + 4 * t_c) / dt))   # closing the 2 nm gap, then 4 collision times
    out = lammps.run(ENERGY, tmp_path, dict(E=E, gamma=gamma, v0=v0, dt=dt, nsteps=nsteps, every=10))
    rows = energies(out)
    assert len(rows) > 20
    e0 = rows[0][1]
    assert max(e for _, e in rows) <= e0 * (1 + 5e-3)
    if ratio > 1.0:
        assert rows[-1][1] <= e0 * (1 + 1e-6)
    assert all(math.isfinite(e) for _, e in rows)
    assert "resolves the shortest collision" not in out


@pytest.mark.parametrize("wall,message", [
    ("zplane NULL NULL", "zplane NULL NULL defines no wall"),
    ("cylinder w 0 0 1e-5", "cylinder axis w must be x, y or z"),
    ("zplane 0.0 NULL stiff 3", "unknown keyword stiff"),
])
def test_bad_wall_input_is_named(tmp_path, wall, message):
    with pytest.raises(RuntimeError, match=message):
        wall_impact(tmp_path, wall, (0, 0, 1e-5), (0, 0, 0), nsteps=1)


def test_bad_wall_material_is_named(tmp_path):
    # The material check pair_coeff uses, applied to the wall's keywords.
    text = WALL.replace("fix         wall all wall/jkr E rigid", "fix         wall all wall/jkr E -5")
    with pytest.raises(RuntimeError, match=r"fix wall/jkr: wall Young's modulus E = -5 must be > 0 \(or rigid\)"):
        lammps.run(text, tmp_path, dict(wall="zplane 0.0 NULL", x=0, y=0, z=1e-5, vx=0, vy=0, vz=0, e=0.5,
                                        gamma=0.0, nsteps=1))


def test_missing_pair_coefficient_is_named(tmp_path):
    text = WALL.replace("e ${e} mu 0.3 gamma ${gamma} hysteresis 0.5\nfix", "e ${e} gamma ${gamma} hysteresis 0.5\nfix")
    with pytest.raises(RuntimeError, match="pair_coeff jkr/rolling: missing sliding friction coefficient 'mu'"):
        lammps.run(text, tmp_path, dict(wall="zplane 0 NULL", x=0, y=0, z=1e-5, vx=0, vy=0, vz=0, e=0.5, gamma=0.0, nsteps=1))


def test_settling_example_reaches_the_terminal_velocity(tmp_path):
    # examples/settling/settling.in (the three styles together), shortened to 0.03 s = 20 tau_p:
    # the cloud falls at the Stokes terminal velocity 8.175 mm/s (1 %) before any sphere lands.
    text = (lammps.REPO / "examples" / "settling" / "settling.in").read_text()
    r = lammps.results(lammps.run(text, tmp_path, dict(nsteps=200000)))
    assert -r["vz"] == pytest.approx(1500 * 9.81 * 1e-8 / 18e-3, rel=0.01, abs=0)
