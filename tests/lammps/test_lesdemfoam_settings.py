"""LAMMPS + lesDemFoam at the pipe case's own settings: backward in time, startFrom latestTime,
PISO with 2 correctors, implicit momentum exchange (tests/openfoam/periodic_box, a 1 mm periodic
cube of 8^3 cells). What these check is what convenient settings (Euler, startTime, explicit) hid:
the fluid volume fraction's time levels at a start and a restart, a continuity-consistent
predictor, an implicit source that is exactly minus the particles' force, the fluid's clock, a
coupled restart that equals the unsplit run, and a final write that is never cut short.

Columns of <case>/jkrflow.dat (lesDemFoam, one line per exchange): 0 DEM step, 1 time, 2 particle
volume on the mesh, 3-5 rho_f sum(U V), 6-8 rho_f sum(alpha_f U V), 9-11 pressure impulse,
12 kinetic energy, 13 sum(ddt(alpha) V), 14 p at the reference cell, 15-17 the particles' momentum
source rho_f sum((S - K U^n) V) of the step, 18 CFD steps of this start, 19 max K dt."""
import math
import re

import numpy as np
import pytest

from jkrflow import foam, lammps
from test_lesdemfoam_coupling import CASE, CONVERGED, INPUT, LESDEMFOAM, L, RHO_P, STRADDLING, atoms, make_case

pytestmark = pytest.mark.skipif(not LESDEMFOAM, reason="lesDemFoam not built")

# The coupling tests' input up to the particles (plugin, box, atoms, density), then the contact law.
FRESH = INPUT[:INPUT.index("neighbor")] + """pair_style  jkr/rolling
pair_coeff  * * E 1e8 nu 0.3 e 0.5 mu 0.3 gamma 0.0
"""
RESTARTED = """
plugin load ${plugin}
read_restart ${restart}
comm_modify vel yes
"""
BODY = """
neighbor    1e-6 bin
neigh_modify binsize 2.5e-4
atom_modify sort 0 0
fix         cpl ${cplgroup} cfd/couple every ${every} solver ${solver} nprocs ${ncfd} case case force ff timeout 120${scheme}
fix         ff all fluid/force rho 1.2 mu 1.8e-5 field fix cpl ${forces}
${integrate}
timestep    ${dt}
variable    pmx atom mass*vx
variable    pmy atom mass*vy
variable    pmz atom mass*vz
compute     p all reduce sum v_pmx v_pmy v_pmz
thermo_style custom step c_p[1] c_p[2] c_p[3]
thermo_modify format float %.17g
thermo      ${every}
${run}
write_dump  all custom final.dump id x y z vx vy vz modify sort id format float %.17g
"""
STOKES = "drag stokes lift_shear no lift_rotation no torque no"


def lmp(d, text, spheres=(), velocity="", ncfd=1, nprocs=1, every=10, dt=1e-5, forces=STOKES,
        integrate="fix integrate all nve/sphere", run="run 200", restart=None, group="all", scheme=None):
    """Run LAMMPS in d (the case in d/case must exist); return (output, final dump, jkrflow.dat)."""
    text = (text + BODY).replace("${atoms}", atoms(spheres) + "\n" + velocity).replace(
        "${forces}", forces).replace("${integrate}", integrate).replace("${run}", run).replace(
        "${cplgroup}", group).replace("${scheme}", f" scheme {scheme}" if scheme else "")
    v = dict(px=nprocs, dt=dt, every=every, solver=LESDEMFOAM, ncfd=ncfd, rho_p=RHO_P)
    if restart:
        v["restart"] = restart
    out = lammps.run(text, d, v, nprocs=nprocs, env=foam.environment(), timeout=600, with_stderr=True)
    fin = np.atleast_2d(np.loadtxt(d / "final.dump", skiprows=9))
    return out, fin, np.atleast_2d(np.loadtxt(d / "case" / "jkrflow.dat"))


FORCING = """FoamFile { version 2.0; format ascii; class dictionary; object fvOptions; }
momentumSource { type meanVelocityForce; selectionMode all; fields (U); Ubar (0.2 0 0); }
"""


def lmp_error(*args, **kw):
    """The error message of a LAMMPS run that must fail (lmp's arguments)."""
    with pytest.raises(RuntimeError) as err:
        lmp(*args, **kw)
    return str(err.value)


def case(d, coupling="implicit", U=(0, 0, 0), control=None, forcing=False, spinup=False, **kw):
    """The periodic box case in d/case. spinup: first a standalone single-phase run of 5 steps (as
    the pipe's spin-up), so that the coupled run starts from latestTime = that run's last time,
    with its time index (5: backward is second order from the first coupled step, where v1912
    takes Euler for time indices below 2) and its U_0."""
    d.mkdir(parents=True, exist_ok=True)
    c = make_case(d, U, coupling=coupling, **kw)
    if forcing:   # the pipe's driving: meanVelocityForce, whose gradient is state written with the fields
        (c / "constant" / "fvOptions").write_text(FORCING)
    if spinup:
        cd = c / "system" / "controlDict"
        t = cd.read_text()
        cd.write_text(re.sub(r"^endTime\s+[^;]*;", "endTime 5e-6;", re.sub(r"^writeInterval\s+[^;]*;",
                                                                           "writeInterval 5;", t, flags=re.M), flags=re.M))
        foam.run(LESDEMFOAM, c)
        cd.write_text(t)
        assert (c / "5e-06" / "U_0").exists()
    if control:
        cd = c / "system" / "controlDict"
        t = cd.read_text()
        for key, value in control.items():
            t, n = re.subn(rf"^{key}\s+[^;]*;", f"{key} {value};", t, flags=re.M)
            if not n:
                t += f"{key} {value};\n"
        cd.write_text(t)
    return c


def particle_volume(spheres):
    return sum(math.pi / 6 * s[3] ** 3 for s in spheres)


# --- the fluid volume fraction's time levels ----------------------------------------------------

def test_volume_balance_is_exact_at_every_step_from_the_first(tmp_path):
    # Spheres crossing cells, cyclics and each other's cells: the particle volume the mesh holds
    # does not change, so sum(ddt(alpha) V) dt = 0 at every CFD step, the first included (to 1e-12
    # of the particle volume). With alpha's old levels left at 1 the first backward step would
    # see 0.5 V_p of created particle volume. The pressure at the reference cell stays what the
    # pressure equation's reference sets (0): an incompatible source would be dumped there. From
    # a spun-up time, as the pipe (a start at time index 0 takes Euler for the first step).
    case(tmp_path, spinup=True)
    _, _, dat = lmp(tmp_path, FRESH, STRADDLING, velocity="velocity all set 0.5 0.2 0.1")
    vp, dt = particle_volume(STRADDLING), 10 * 1e-5
    steps = dat[dat[:, 18] > 0]
    assert len(steps) == 20 and steps[0, 18] == 1 and steps[0, 1] == pytest.approx(5e-6 + 1e-4, rel=1e-12)
    assert np.all(np.abs(steps[:, 13]) * dt <= 1e-12 * vp), np.abs(steps[:, 13]).max() * dt / vp
    # p at the reference cell: 0 up to the p solver's tolerance (1e-12 on residuals of order 1)
    assert np.all(np.abs(dat[:, 14]) < 1e-9), np.abs(dat[:, 14]).max()


def test_floored_volume_is_spread_not_dumped_at_the_reference_cell(tmp_path):
    # A sphere larger than its cell (d = 1.1 h) moving across cells with alphaMin = 0.5: alpha is
    # floored where it holds more than half a cell, by amounts that change as it moves, so the
    # volume the mesh holds changes: sum(ddt(alpha) V) is not zero (column 13). The pressure
    # equation of the closed box then spreads that net rate over the volume, and p at the
    # reference cell stays at its reference (an incompatible source would be dumped there).
    h = L / 8
    s = [(0.5 * h, 0.5 * h, 0.5 * h, 1.1 * h)]
    case(tmp_path, props="alphaMin 0.5;\n", spinup=True)
    out, _, dat = lmp(tmp_path, FRESH, s, velocity="velocity all set 0.4 0.1 0")
    assert "floored to it" in out
    steps = dat[dat[:, 18] > 0]
    assert np.abs(steps[:, 13]).max() * 1e-4 > 1e-6 * particle_volume(s)
    assert np.all(np.abs(dat[:, 14]) < 1e-9), np.abs(dat[:, 14]).max()


def test_uniform_flow_through_a_frozen_bed_stays_uniform(tmp_path):
    # Rows of cells alternately empty and holding a sphere of 0.3 of the cell's volume (alpha
    # jumps of 0.3 between neighbouring cells along y), particles frozen (no integrator) and
    # without fluid forces; the flow (1, 0, 0.5) m/s runs along the rows. That uniform flow
    # solves the coupled equations exactly, and after 20 CFD steps every cell still has it to
    # 1e-10 (a start that took the bed as created in one step would not).
    h = L / 8
    d = (6 * 0.3 / math.pi) ** (1 / 3) * h
    bed = [((i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h, d) for i in range(8) for j in range(0, 8, 2) for k in range(8)]
    case(tmp_path, U=(1, 0, 0.5), spinup=True)
    _, _, dat = lmp(tmp_path, FRESH, bed, forces="drag none lift_shear no lift_rotation no torque no",
                    integrate="", run="run 200")
    assert np.allclose(dat[:, 2], particle_volume(bed), rtol=1e-12, atol=0)
    last = foam.time_folders(tmp_path / "case")[-1]
    assert float(last.name) == pytest.approx(5e-6 + 200 * 1e-5, rel=1e-9)
    U = foam.read_vector_field(last / "U")
    alpha = foam.read_scalar_field(last / "alphaf")
    assert alpha.min() == pytest.approx(0.7, rel=1e-12, abs=0) and alpha.max() == 1.0
    assert np.abs(U - np.array([1.0, 0.0, 0.5])).max() < 1e-10


@pytest.mark.parametrize("method,ncfd", [("divided", 1), ("centred", 1), ("divided", 2), ("centred", 2)])
def test_volume_fraction_method_divided_or_centred(tmp_path, method, ncfd):
    # A frozen sphere of 0.8 cell diameters reaching 0.04 mm across the face x = 0.5 mm of its
    # cell (cells of 0.125 mm): volumeFraction divided (the default, the paper's) puts the
    # sub-volumes that lie across the face in the neighbour cell (10 of the 29: per shell the -x axis
    # point and the 4 diagonal points at x = -0.5 s, s = 0.62 and 0.92 radii); centred puts the whole
    # volume in the centre's cell, alpha = 1 - V_p/V_cell there and 1 elsewhere (1e-12). Either way the
    # mesh holds the particle's volume. On 2 CFD ranks the face is the processor boundary (the
    # particle is routed to both ranks; centred, the other rank must add nothing: the cells below
    # 1 are counted over both ranks' fields).
    h = L / 8
    sphere = [(4 * h + 0.08 * h, 2.5 * h, 5.5 * h, 0.8 * h)]
    props = "" if method == "divided" else "volumeFraction centred;\n"
    case(tmp_path, spinup=ncfd == 1, props=props, ncfd=ncfd)
    out, _, dat = lmp(tmp_path, FRESH, sphere, forces="drag none lift_shear no lift_rotation no torque no",
                      integrate="", run="run 20", ncfd=ncfd)
    assert f"volumeFraction {method}" in out
    assert np.allclose(dat[:, 2], particle_volume(sphere), rtol=1e-12, atol=0)
    vp = particle_volume(sphere) / h**3
    if ncfd > 1:
        alpha = np.concatenate([foam.read_scalar_field(foam.time_folders(d)[-1] / "alphaf")
                                for d in sorted((tmp_path / "case").glob("processor*"))])
        assert np.count_nonzero(alpha < 1) == (1 if method == "centred" else 2)
        assert np.sort(alpha)[0] == pytest.approx(1 - (vp if method == "centred" else 19 * vp / 29), rel=1e-12)
        return
    alpha = foam.read_scalar_field(foam.time_folders(tmp_path / "case")[-1] / "alphaf")
    centre, neighbour = 4 + 8 * 2 + 64 * 5, 3 + 8 * 2 + 64 * 5
    if method == "centred":
        assert alpha[centre] == pytest.approx(1 - vp, rel=1e-12) and np.count_nonzero(alpha < 1) == 1
    else:
        assert alpha[neighbour] == pytest.approx(1 - 10 * vp / 29, rel=1e-12)
        assert alpha[centre] == pytest.approx(1 - 19 * vp / 29, rel=1e-12) and np.count_nonzero(alpha < 1) == 2


def test_unknown_volume_fraction_method_is_named(tmp_path):
    case(tmp_path, props="volumeFraction nearest;\n")
    err = lmp_error(tmp_path, FRESH, STRADDLING, run="run 10")
    assert "volumeFraction nearest is not one of: divided centred" in err


@pytest.mark.parametrize("props,message", [
    ("momentumCoupling semiImplicit;", "momentumCoupling semiImplicit is not one of: explicit implicit"),
    ("sampling partial;", "sampling partial is not one of: local full"),
    ("alphaMin 0;", "alphaMin 0 must be in (0, 1)"),
    ("alphaMin 1.5;", "alphaMin 1.5 must be in (0, 1)"),
    ("momentumCoupleing explicit;", "unknown entry momentumCoupleing (expected momentumCoupling, alphaMin"),
    ("smoothing { width -1e-4; }", "smoothing width -0.0001 must be >= 0"),
    ("smoothing { width 1e-4; steps 0; }", "smoothing steps 0 must be >= 1"),
    ("smoothing { width 1e-4; tolerance 2; }", "smoothing tolerance 2 must be in (0, 1)"),
    ("smoothing 1e-4;", "smoothing must be a dictionary"),
    ("smoothing { widht 1e-4; }", "smoothing: unknown entry widht"),
    ("particleLocator octree;", "particleLocator octree is not one of: faceWalk"),
    ("fluidSampler cellAverage;", "fluidSampler cellAverage is not one of: cellPoint"),
    ("log { type nosuchLog; }", "log { type nosuchLog; } is not a function object"),
    ("handshakeTimeout 0;", "handshakeTimeout 0 must be > 0 (s)"),
    ("exchangeTimeout 0;", "exchangeTimeout 0 must be > 0 (s)"),
    ("disconnectTimeout -1;", "disconnectTimeout -1 must be > 0 (s)"),
])
def test_bad_coupling_properties_are_named(tmp_path, props, message):
    case(tmp_path, props=props + "\n")
    err = lmp_error(tmp_path, FRESH, STRADDLING, run="run 10")
    assert message in err


def test_the_coupling_settings_are_echoed_with_their_values(tmp_path):
    # The solver's log line lists every setting of constant/demCouplingProperties with the value in
    # force: the run-time selected types (their defaults here), alphaMin and the timeouts (two set,
    # the handshake's the default); demCoupling checks that the connection waits with these.
    case(tmp_path, props="exchangeTimeout 200;\ndisconnectTimeout 30;\nalphaMin 0.1;\n")
    out, _, dat = lmp(tmp_path, FRESH, STRADDLING, run="run 10")
    echo = out[out.index("demCouplingProperties: "):].split("\n")[0]
    for setting in ("momentumCoupling implicit", "volumeFraction divided", "alphaMin 0.1", "smoothing { width 0;",
                    "continuityCorrection", "fluidSampler cellPoint", "sampling local", "particleLocator faceWalk",
                    "log demCouplingLog", "handshakeTimeout 300", "exchangeTimeout 200", "disconnectTimeout 30"):
        assert setting in echo, (setting, echo)
    assert dat.shape == (2, 23)   # the log: the sample at the start and one step, all its columns


def test_a_viscosity_other_than_the_dem_sides_is_refused(tmp_path):
    # constant/transportProperties with nu 1e-5 against fix fluid/force's mu/rho = 1.5e-5: the
    # solver refuses the setup, and LAMMPS ends naming both values.
    c = case(tmp_path)
    tp = c / "constant" / "transportProperties"
    text = tp.read_text()
    tp.write_text(re.sub(r"^nu\s+[^;]*;", "nu              1e-05;", text, flags=re.M))
    assert tp.read_text() != text
    err = lmp_error(tmp_path, FRESH, STRADDLING, run="run 10")
    assert "the kinematic viscosity nu = " in err and "differs from mu/rho" in err


def test_a_mesh_shorter_than_the_box_is_refused(tmp_path):
    # A mesh of 0.9 mm along the periodic x against the LAMMPS box of 1 mm: refused, naming both.
    c = case(tmp_path)
    bm = c / "system" / "blockMeshDict"
    bm.write_text(bm.read_text().replace("vertices ((0 0 0) (1 0 0) (1 1 0) (0 1 0) (0 0 1) (1 0 1) (1 1 1) (0 1 1));",
                                         "vertices ((0 0 0) (0.9 0 0) (0.9 1 0) (0 1 0) (0 0 1) (0.9 0 1) (0.9 1 1) (0 1 1));"))
    foam.run("blockMesh", c)
    err = lmp_error(tmp_path, FRESH, STRADDLING, run="run 10")
    assert "along the periodic direction x, the LAMMPS box" in err


# --- the implicit momentum source ---------------------------------------------------------------

def test_implicit_source_is_minus_the_particles_force_at_the_current_velocity(tmp_path):
    # Particles decelerated by drag only: the impulse the fluid gets each CFD step, evaluated at
    # the velocity it starts from, equals minus the particles' momentum change over that
    # interval (velocity Verlet: m dv = N dt F_avg exactly), to 1e-12 of it.
    case(tmp_path)
    _, _, dat = lmp(tmp_path, FRESH, STRADDLING, velocity="velocity all set 0.5 0.2 0.1")
    p = thermo3(tmp_path)
    n = 0
    for r in dat[dat[:, 18] > 0]:
        s = int(r[0])
        dP = np.array(p[s]) - np.array(p[s - 10])
        src = r[15:18] * 10 * 1e-5
        np.testing.assert_allclose(src, -dP, rtol=0, atol=1e-12 * np.abs(dP).max())
        n += 1
    assert n == 20


def test_momentum_equation_takes_the_implicit_source(tmp_path):
    # Euler and PIMPLE converged in each step, so that the fluid momentum of one time level is
    # what the equations balance: rho_f sum(alpha U V) changes in each step by the pressure
    # impulse on the particles' volume plus dt times the source at the step's end velocity,
    # rho_f sum((S - K U^n+1) V) (1e-9 of the change). That end source differs from the start's
    # (-sum F) by the implicit part K dt (U^n+1 - U^n): the first-order deficit, visible here.
    case(tmp_path, ddt="Euler", pimple=CONVERGED)
    _, _, dat = lmp(tmp_path, FRESH, STRADDLING, velocity="velocity all set 0.5 0.2 0.1", run="run 100")
    rows = dat[dat[:, 18] > 0]
    assert len(rows) == 10
    prev = dat[0]
    for r in rows:
        dPa, dI = r[6:9] - prev[6:9], r[9:12] - prev[9:12]
        np.testing.assert_allclose(dPa - dI, 1e-4 * r[20:23], rtol=0, atol=1e-9 * np.abs(dPa).max())
        assert np.abs(r[15:18] - r[20:23]).max() > 1e-4 * np.abs(r[15:18]).max()
        prev = r


def test_lift_reaches_the_fluid_in_its_own_direction(tmp_path):
    # A sphere at rest in the stream U = (1, 0, 0) spinning about z, with rotational lift only (no
    # drag): its force is along -y (Omega_rel x w), and the fluid's source is minus that force
    # (1e-12), along +y: its x part is only what the y-velocity the fluid of its cell gets (a few
    # mm/s per step) turns into lift (< 1e-2). A source built as -K (U - <v>) would point along
    # the slip, x.
    case(tmp_path, U=(1, 0, 0))
    s = [(5e-4, 5e-4, 5e-4, 5e-5)]
    _, _, dat = lmp(tmp_path, FRESH, s, velocity="set atom 1 omega 0 0 2000",
                    forces="drag none lift_shear no lift_rotation yes torque no", run="run 100")
    p = thermo3(tmp_path)
    for r in dat[dat[:, 18] > 0]:
        src = r[15:18]
        assert src[1] > 0
        assert abs(src[0]) <= 1e-2 * src[1] and abs(src[2]) <= 1e-2 * src[1]
        dP = np.array(p[int(r[0])]) - np.array(p[int(r[0]) - 10])
        np.testing.assert_allclose(src * 1e-4, -dP, rtol=0, atol=1e-12 * abs(dP[1]))


def test_implicit_coefficient_is_the_drag_rate_where_the_cell_slip_vanishes(tmp_path):
    # Two spheres in one cell whose volume-weighted mean velocity is the fluid's (zero cell slip)
    # while their drags do not cancel: the implicit coefficient is sum(3 pi mu d)/(rho_f V_cell),
    # the drag rate of the cell (1e-12), not |sum F|/|slip| (unbounded here), and the fluid stays
    # finite and bounded by the velocities present.
    # The spheres move slowly (U = 0.01 m/s) so that they stay in their cell.
    h = L / 8
    d1, d2, U, a1 = 4e-5, 2e-5, 0.01, 0.001
    a2 = a1 * (d1 / d2) ** 3
    s = [(0.3 * h, 0.3 * h, 0.3 * h, d1), (0.7 * h, 0.7 * h, 0.7 * h, d2)]
    case(tmp_path, U=(U, 0, 0))
    _, fin, dat = lmp(tmp_path, FRESH, s, velocity=f"set atom 1 vx {U - a1!r}\nset atom 2 vx {U + a2!r}",
                      run="run 100")
    K = 3 * math.pi * 1.8e-5 * (d1 + d2) / (1.2 * h**3)
    np.testing.assert_allclose(dat[dat[:, 18] > 0, 19], K * 10 * 1e-5, rtol=1e-12, atol=0)
    ux = dat[:, 3] / (1.2 * L**3)
    assert np.all(np.isfinite(dat[:, 3:6])) and np.all((ux > U - a1) & (ux < U + a2))


# --- the fluid's clock --------------------------------------------------------------------------

def test_write_times_do_not_change_the_cfd_step(tmp_path):
    # writeControl adjustableRunTime with a write interval of 2.5 CFD steps: OpenFOAM would shorten
    # steps to land on the write times; the coupled solver keeps dt_CFD = N dt_DEM exactly, so
    # the CFD time of each exchange is its DEM time (1e-12 relative).
    case(tmp_path, control=dict(writeControl="adjustableRunTime", writeInterval="2.5e-4"))
    _, _, dat = lmp(tmp_path, FRESH, STRADDLING, velocity="velocity all set 0.5 0.2 0.1")
    np.testing.assert_allclose(dat[:, 1], dat[:, 0] * 1e-5, rtol=1e-12, atol=0)
    written = foam.time_folders(tmp_path / "case")
    assert len(written) > 5


def test_courant_number_above_the_limit_is_a_warning_naming_the_step(tmp_path):
    # U = 2 m/s through 0.125 mm cells with dt_CFD = 1e-4 s: Co = 1.6 > maxCo = 0.5.
    case(tmp_path, U=(2, 0, 0), control=dict(maxCo="0.5"))
    out, _, _ = lmp(tmp_path, FRESH, [(5e-4, 5e-4, 5e-4, 2e-5)], run="run 30")
    m = re.search(r"Courant number ([0-9.eE+-]+) at DEM step 10 \(time [0-9.eE+-]+\) exceeds maxCo 0.5", out)
    assert m and float(m.group(1)) == pytest.approx(1.6, rel=0.01)   # (the sphere perturbs the stream)


# --- coupled restart ----------------------------------------------------------------------------

def split_and_unsplit(tmp_path, coupling, steps=100, split=50, after=20, dt=1e-5, ncfd=1, forcing=False,
                      output=False, scheme=None):
    """The same coupled run, unsplit and split by write_restart/read_restart at step `split`; the
    first part runs `after` steps past the restart, so that the case's latestTime is later than
    the restart and the solver must start from the restart's own time. output: the restart file
    comes from LAMMPS's restart output (restart N) inside one run, not from write_restart.
    scheme: fix cfd/couple's coupling scheme (default sequential)."""
    vel = "velocity all set 0.5 0.2 0.1"
    kw = dict(dt=dt, ncfd=ncfd, scheme=scheme)
    case(tmp_path / "one", coupling=coupling, ncfd=ncfd, forcing=forcing)
    _, one, dat1 = lmp(tmp_path / "one", FRESH, STRADDLING, velocity=vel, run=f"run {steps}", **kw)
    case(tmp_path / "two", coupling=coupling, ncfd=ncfd, forcing=forcing)
    first = (f"restart {split} restart.*\nrun {split + after}" if output
             else f"run {split}\nwrite_restart restart.{split}\nrun {after}")
    lmp(tmp_path / "two", FRESH, STRADDLING, velocity=vel, run=first, **kw)
    out, two, dat2 = lmp(tmp_path / "two", RESTARTED, run=f"run {steps - split}", restart=f"restart.{split}", **kw)
    return one, two, dat1, dat2, out


def test_coupled_restart_equals_the_unsplit_run(tmp_path):
    # Explicit exchange: positions and velocities after 5 exchanges past the restart within 1e-8
    # relative of the unsplit run's (measured: identical to round-off), and the volume balance of
    # the first step after the restart is exact.
    one, two, dat1, dat2, out = split_and_unsplit(tmp_path, "explicit")
    assert "starting from time" in out
    np.testing.assert_allclose(two[:, 1:4], one[:, 1:4], rtol=1e-8, atol=0)
    np.testing.assert_allclose(two[:, 4:7], one[:, 4:7], rtol=1e-8, atol=1e-12)
    # the lines of the restarted solver: after its first exchange (a sample at step 50)
    begin = np.nonzero((dat2[:, 0] == 50) & (dat2[:, 18] == 0))[0][-1]
    restarted = dat2[begin + 1:]
    assert restarted[0, 18] == 1 and int(restarted[0, 0]) == 60 and len(restarted) == 5
    assert np.all(np.abs(restarted[:, 13]) * 1e-4 <= 1e-12 * particle_volume(STRADDLING))


@pytest.mark.parametrize("coupling,output", [("explicit", False), ("implicit", True)])
def test_coupled_restart_of_a_driven_flow_on_two_cfd_ranks(tmp_path, coupling, output):
    # The pipe's conditions for a restart: the flow driven by meanVelocityForce (its gradient is
    # state written only at write times), 2 CFD ranks (decomposed case: the master picks the
    # time folder for both), a CFD step of 1e-5/3 x 10 s whose time names (timePrecision 8) do
    # not read back to the time exactly, implicit exchange too, and a restart file written by
    # LAMMPS's restart output within a run: within 1e-8 as well.
    one, two, _, _, out = split_and_unsplit(tmp_path, coupling, dt=1e-5 / 3, ncfd=2, forcing=True, output=output)
    assert "starting from time" in out
    np.testing.assert_allclose(two[:, 1:4], one[:, 1:4], rtol=1e-8, atol=0)
    np.testing.assert_allclose(two[:, 4:7], one[:, 4:7], rtol=1e-8, atol=1e-12)


def test_lagged_coupled_restart_equals_the_unsplit_lagged_run(tmp_path):
    # Lagged, the first interval after the restart must get the field before the restart's last
    # CFD step, which the restarted solver reads from U_0 of the restart's time folder (backward
    # writes it): two-way, implicit, driven, on 2 CFD ranks, within 1e-8 of the unsplit lagged
    # run. Were the restart to sample U instead, the interval would see a field one step newer:
    # with U_0 removed from the restart's folders the split run differs from the unsplit one by
    # 1.4e-6 in the positions and 7e-6 in the velocities (measured), so 1e-8 tells the two apart.
    one, two, _, _, out = split_and_unsplit(tmp_path, "implicit", dt=1e-5 / 3, ncfd=2, forcing=True, scheme="lagged")
    assert "starting from time" in out and "lagged" in out and "no U_0" not in out
    np.testing.assert_allclose(two[:, 1:4], one[:, 1:4], rtol=1e-8, atol=0)
    np.testing.assert_allclose(two[:, 4:7], one[:, 4:7], rtol=1e-8, atol=1e-12)


def test_restart_not_at_an_exchange_is_a_named_error(tmp_path):
    case(tmp_path)
    out, _, _ = lmp(tmp_path, FRESH, STRADDLING, velocity="velocity all set 0.5 0 0", run="run 55\nwrite_restart r.55")
    assert "restart file at step 55, not an exchange" in out
    err = lmp_error(tmp_path, RESTARTED, run="run 20", restart="r.55")
    assert "written at step 55, which is not a multiple of every 10" in err


def test_restart_interval_not_a_multiple_of_every_is_a_named_error(tmp_path):
    case(tmp_path)
    err = lmp_error(tmp_path, FRESH, STRADDLING, run="restart 15 r.*\nrun 30")
    assert "restart files every 15 steps, which is not a multiple of every 10" in err


def test_restart_whose_fluid_fields_are_missing_or_of_another_step_is_a_named_error(tmp_path):
    # The solver looks for the time folder that records the restart's DEM step. One that records
    # another step is not it (as if purged): a refused setup naming the step and time; the right
    # step in a folder of another time: named too.
    case(tmp_path)
    out, _, _ = lmp(tmp_path, FRESH, STRADDLING, velocity="velocity all set 0.5 0 0", run="run 50\nwrite_restart r.50")
    m = re.search(r"the solver wrote its fields at time ([0-9.eE+-]+) with step 50", out)
    assert m
    folder = [p for p in foam.time_folders(tmp_path / "case") if abs(float(p.name) - float(m.group(1))) < 1e-12][0]
    state = folder / "uniform" / "jkrflowCoupling"
    text = state.read_text()
    state.write_text(text.replace('"50"', '"40"'))
    err = lmp_error(tmp_path, RESTARTED, run="run 20", restart="r.50")
    assert "the fields written with the LAMMPS restart file (DEM step 50, CFD time 0.00050000000000000001) " \
           "are not in the case" in err
    state.write_text(text)
    folder.rename(folder.parent / "0.0007")
    err = lmp_error(tmp_path, RESTARTED, run="run 20", restart="r.50")
    assert "the time folder 0.0007 holds the fields of DEM step 50 but the LAMMPS restart file names CFD time " \
           "0.00050000000000000001" in err


def test_a_step_jump_while_coupled_is_a_named_error(tmp_path):
    case(tmp_path)
    err = lmp_error(tmp_path, FRESH, STRADDLING, run="run 20\nreset_timestep 100\nrun 20")
    assert "the step jumped from 20 (the last exchange) to 100 while coupled" in err


def test_coupled_run_starting_off_an_exchange_step_is_a_named_error(tmp_path):
    case(tmp_path)
    err = lmp_error(tmp_path, FRESH + "reset_timestep 55\n", STRADDLING, run="run 20")
    assert "the coupled run starts at step 55, which is not a multiple of every 10" in err


# --- atoms and groups ---------------------------------------------------------------------------

def test_atoms_created_between_exchanges_feel_no_fluid_until_sampled(tmp_path):
    # fix pour inserts spheres at a step that is not an exchange: until the next exchange their
    # fluid force is exactly zero (they see the fluid moving with them), from it on it is drag.
    case(tmp_path, U=(1, 0, 0))
    integrate = ("fix integrate all nve/sphere\nfix g all gravity 1e-3 vector 0 0 -1\n"
                 "region slab block 1e-4 9e-4 1e-4 9e-4 6e-4 9e-4\n"
                 "fix ins all pour 3 1 4767548 region slab diam one 2e-5 dens 2500 2500 vel 0 0 0 0 -0.1\n"
                 "dump f all custom 1 f.dump id f_ff[1]\ndump_modify f sort id")
    lmp(tmp_path, FRESH, [(5e-4, 5e-4, 2e-4, 2e-5)], integrate=integrate, run="run 25")
    frames = {}
    for block in (tmp_path / "f.dump").read_text().split("ITEM: TIMESTEP\n")[1:]:
        lines = block.splitlines()
        frames[int(lines[0])] = {int(l.split()[0]): float(l.split()[1]) for l in lines[8:]}
    new = [s for s in frames if len(frames[s]) > 1]
    first = min(new)
    assert first % 10 != 0
    ids = [i for i in frames[first] if i != 1]
    for s in range(first, (first // 10 + 1) * 10 + 1):
        assert all(frames[s][i] == 0.0 for i in ids), s
    after = (first // 10 + 1) * 10 + 1
    assert all(frames[after][i] > 0 for i in ids)


def test_fluid_force_atoms_outside_the_coupling_group_are_a_named_error(tmp_path):
    # fix fluid/force on all atoms, fix cfd/couple on atom 1 only: the others would get no sample.
    case(tmp_path)
    err = lmp_error(tmp_path, FRESH + "group one id 1\n", STRADDLING, run="run 10", group="one")
    assert "4 atoms of fix ff's group all (atom" in err
    assert "are not in this fix's group one" in err


def thermo3(d):
    rows = {}
    for line in (d / "log.lammps").read_text().split("Loop time")[0].splitlines():
        w = line.split()
        if len(w) == 4 and w[0].isdigit():
            rows[int(w[0])] = tuple(float(x) for x in w[1:])
    return rows


# --- shutdown -----------------------------------------------------------------------------------

def test_a_large_final_write_is_never_cut_short(tmp_path):
    # 100^3 = 1M cells written in ASCII at 17 digits at LAMMPS's last step (U, U_0, p, phi,
    # phi_0, alphaf, alphaf_0: about 0.3 GB). LAMMPS waits for that step's samples, and at the
    # end for the solver's acknowledgement (up to the fix's timeout) before it disconnects,
    # instead of giving it a fixed 30 s: every field file is complete and the solver ends.
    import shutil
    import time
    c = tmp_path / "case"
    shutil.copytree(CASE, c)
    bm = c / "system" / "blockMeshDict"
    bm.write_text(bm.read_text().replace("(8 8 8) simpleGrading", "(100 100 100) simpleGrading"))
    fs = c / "system" / "fvSolution"
    fs.write_text(fs.read_text().replace("tolerance 1e-12;", "tolerance 1e-6;"))
    foam.run("blockMesh", c)
    t0 = time.time()
    out, _, dat = lmp(tmp_path, FRESH, [(5e-4, 5e-4, 5e-4, 2e-5)], velocity="velocity all set 0.5 0 0", run="run 20")
    wall = time.time() - t0
    assert "End" in out.split("Loop time")[-1] or "End\n" in out
    last = c / "0.0002"
    for name in ("U", "U_0", "p", "phi", "alphaf", "alphaf_0"):
        text = (last / name).read_text()
        assert text.rstrip().endswith("// ************************************************************************* //"), name
        assert f"internalField   nonuniform List<{'vector' if name.startswith('U') else 'scalar'}>" in text \
            or "internalField   uniform" in text, name
    m = re.search(r"the fields of time 0.0002 written \([^)]*\) in ([0-9.eE+-]+) s", out)
    assert m
    print(f"1M-cell coupled run: {wall:.1f} s, of which the final write {float(m.group(1)):.1f} s")
