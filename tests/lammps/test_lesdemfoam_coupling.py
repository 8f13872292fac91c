"""LAMMPS coupled to lesDemFoam (spawned by fix cfd/couple) on a fully periodic 1 mm cube of 8^3
cells (tests/openfoam/periodic_box): the divided-particle volume fraction holds exactly the
particles' volume, a one-way uniform stream gives the prescribed-field trajectory, the explicit
momentum exchange conserves momentum, DEM x CFD decompositions agree, and the two-way Stokes
relaxation has the analytic rate with alpha_f in the fluid's inertia (model A, the paper's
eqs. 1-2: the fluid momentum is rho_f sum(alpha_f U V)). The scenarios are those of
coupling_scenarios.py for lesDemFoam: the ones shared with the stand-in solver (test_coupling.py)
and those of the mesh and the solver's settings.

Columns of <case>/jkrflow.dat: step, time, particle volume on the mesh, rho_f sum(U V) (3),
rho_f sum(alpha_f U V) (3), the pressure impulse on the particles' volume (3), fluid kinetic
energy."""
import math
import os
import pathlib
import re
import shutil

import numpy as np
import pytest

import coupling_scenarios
from jkrflow import foam, lammps, theory

LESDEMFOAM = os.environ.get("JKRFLOW_LESDEMFOAM", "")
CASE = pathlib.Path(__file__).resolve().parents[1] / "openfoam" / "periodic_box"
pytestmark = pytest.mark.skipif(not os.access(LESDEMFOAM, os.X_OK), reason="lesDemFoam not built")

# The scenarios of coupling_scenarios.SCENARIOS that apply to lesDemFoam: each implemented below by
# a function registered under its name, run by test_scenario with each variant's parameters.
SCENARIO = coupling_scenarios.Registry(coupling_scenarios.LESDEMFOAM)


@pytest.mark.parametrize("name,params", coupling_scenarios.cases(coupling_scenarios.LESDEMFOAM))
def test_scenario(name, params, request):
    SCENARIO.run(name, params, request)


def test_the_implemented_scenarios_are_the_listed_ones():
    SCENARIO.check_listed()


RHO_P, RHO_F, MU, L = 2500.0, 1.2, 1.8e-5, 1e-3

INPUT = lammps.preamble("0 1e-3 0 1e-3 0 1e-3", "p p p", processors="${px} 1 1") + """
${atoms}
set         type 1 density ${rho_p}
neighbor    1e-6 bin
neigh_modify binsize 2.5e-4
atom_modify sort 0 0
pair_style  jkr/rolling
pair_coeff  * * E 1e8 nu 0.3 e 0.5 mu 0.3 gamma 0.0
${field}
fix         integrate all nve/sphere
timestep    ${dt}
variable    pmx atom mass*vx
variable    pmy atom mass*vy
compute     p all reduce sum v_pmx v_pmy
thermo_style custom step c_p[1] c_p[2]
thermo_modify format float %.17g
thermo      ${every}
run         ${nsteps}
write_dump  all custom final.dump id x y z vx vy vz modify sort id format float %.17g
"""
COUPLED = ("fix cpl all cfd/couple every ${every} solver ${solver} nprocs ${ncfd} case case force ff "
           "two_way ${two_way} timeout 120\n"
           "fix ff all fluid/force rho 1.2 mu 1.8e-5 field fix cpl drag stokes lift_shear no lift_rotation no torque no")
PRESCRIBED = ("fix ff all fluid/force rho 1.2 mu 1.8e-5 field uniform 1.0 0 0 drag stokes lift_shear no "
              "lift_rotation no torque no")


def to_channel(case, kind="wall"):
    # Walls (or symmetry planes: kind symmetryPlane) at y = 0 and 1 mm instead of the y cyclics (a
    # channel, periodic in x and z).
    bm = case / "system" / "blockMeshDict"
    t = bm.read_text()
    t = t.replace("ylo { type cyclic; neighbourPatch yhi; faces ((0 1 5 4)); }", f"ylo {{ type {kind}; faces ((0 1 5 4)); }}")
    t = t.replace("yhi { type cyclic; neighbourPatch ylo; faces ((3 7 6 2)); }", f"yhi {{ type {kind}; faces ((3 7 6 2)); }}")
    bm.write_text(t)
    for name, wall in (("U", "noSlip"), ("p", "zeroGradient")):
        f = case / "0" / name
        bc = wall if kind == "wall" else kind
        f.write_text(f.read_text().replace('boundaryField   { ".*" { type cyclic; } }',
                                           f'boundaryField   {{ "y.*" {{ type {bc}; }} "(x|z).*" {{ type cyclic; }} }}'))


# PIMPLE iterated to convergence within each step: the momentum budget is then exact to round-off
# (PISO's two correctors leave a splitting error of ~1e-5 of the momentum exchanged per step in
# the straddling scene: bench/momentum_budget.sh).
CONVERGED = ('PIMPLE { nOuterCorrectors 50; nCorrectors 2; nNonOrthogonalCorrectors 0; pRefCell 0; pRefValue 0;'
             ' residualControl { "(U|p)" { tolerance 1e-13; relTol 0; } } }')
WALE = """simulationType LES;
LES { LESModel WALE; turbulence on; printCoeffs on; delta cubeRootVol; cubeRootVolCoeffs { deltaCoeff 1; } }
"""


NUT = """FoamFile { version 2.0; format ascii; class volScalarField; object nut; }
dimensions      [0 2 -1 0 0 0 0];
internalField   uniform 0;
boundaryField   { ".*" { type cyclic; } }
"""


def make_case(d, U=(0, 0, 0), ncfd=1, coupling="implicit", channel=False, pimple=None, les=False, nut=True,
              ddt="backward", props="", grad=None, cells=8):
    # cells: per direction (the case's 8); pimple: a PIMPLE dictionary to use instead of the case's (PISO, 2 correctors); ddt: the time
    # scheme (the case's, the pipe's, is backward)
    case = d / "case"
    shutil.copytree(CASE, case)
    fv = case / "system" / "fvSchemes"
    fv.write_text(fv.read_text().replace("default backward;", f"default {ddt};"))
    if grad:
        fv.write_text(re.sub(r"gradSchemes\s*\{[^}]*\}", f"gradSchemes {{ default {grad}; }}", fv.read_text()))
    if channel:
        to_channel(case, channel if isinstance(channel, str) else "wall")
    if cells != 8:
        bm = case / "system" / "blockMeshDict"
        bm.write_text(bm.read_text().replace("(8 8 8)", f"({cells} {cells} {cells})"))
    if pimple:
        fs = case / "system" / "fvSolution"
        fs.write_text(re.sub(r"PIMPLE\s*\{[^}]*\}", pimple, fs.read_text()))
    if les:
        tp = case / "constant" / "turbulenceProperties"
        tp.write_text(tp.read_text().replace("simulationType  laminar;\n", WALE))
        if nut:
            # zeroGradient at walls, as the pipe case has it
            nut_y = channel if isinstance(channel, str) else "zeroGradient"
            (case / "0" / "nut").write_text(NUT if not channel else NUT.replace(
                '".*" { type cyclic; }', f'"y.*" {{ type {nut_y}; }} "(x|z).*" {{ type cyclic; }}'))
    (case / "constant" / "demCouplingProperties").write_text(
        'FoamFile { version 2.0; format ascii; class dictionary; object demCouplingProperties; }\n'
        f"momentumCoupling {coupling};\n{props}")
    u = (case / "0" / "U").read_text().replace("uniform (1 0 0)", f"uniform ({U[0]} {U[1]} {U[2]})")
    (case / "0" / "U").write_text(u)
    foam.run("blockMesh", case)
    if ncfd > 1:
        foam.run("decomposePar", case)
    return case


def atoms(spheres):
    lines = []
    for k, (x, y, z, d) in enumerate(spheres, start=1):
        lines.append(f"create_atoms 1 single {x!r} {y!r} {z!r}\nset atom {k} diameter {d!r}")
    return "\n".join(lines)


def run(d, spheres, ncfd=1, nprocs=1, two_way="yes", U=(0, 0, 0), dt=1e-5, every=10, nsteps=200, velocity="",
        prescribed=False, coupling="implicit", channel=False, pimple=None, les=False, rho_p=RHO_P, nut=True,
        ddt="backward", props="", forces=None, grad=None, extra="", scheme=None, mesh_cells=8):
    d.mkdir(parents=True, exist_ok=True)
    if not prescribed:
        make_case(d, U, ncfd, coupling, channel, pimple, les, nut, ddt, props, grad, mesh_cells)
    text = INPUT.replace("${atoms}", atoms(spheres) + "\n" + velocity).replace(
        "${field}", PRESCRIBED if prescribed else COUPLED)
    if forces:
        text = text.replace("drag stokes lift_shear no lift_rotation no torque no", forces)
    if scheme:
        text = text.replace("two_way ${two_way}", "two_way ${two_way} scheme " + scheme)
    text += extra
    if channel:
        text = text.replace("boundary    p p p", "boundary    p f p")
    v = dict(px=nprocs, dt=dt, every=every, nsteps=nsteps, solver=LESDEMFOAM, ncfd=ncfd, two_way=two_way,
             rho_p=rho_p)
    out = lammps.run(text, d, v, nprocs=nprocs, env=foam.environment(), timeout=600, with_stderr=True)
    fin = np.atleast_2d(np.loadtxt(d / "final.dump", skiprows=9))
    dat = None if prescribed else np.atleast_2d(np.loadtxt(d / "case" / "jkrflow.dat"))
    return out, fin, dat


def thermo(d):
    # From LAMMPS's log file: the spawned solver writes to the same stdout as LAMMPS.
    rows = {}
    for line in (d / "log.lammps").read_text().split("Loop time")[0].splitlines():
        w = line.split()
        if len(w) == 3 and w[0].isdigit():
            rows[int(w[0])] = (float(w[1]), float(w[2]))
    return rows


# Spheres of 0.8 cell diameter placed across cell faces, cell corners, the processor boundary of
# the 2-rank decomposition (x = 0.5 mm), and the cyclic patches (near x, y, z = 0 and 1 mm).
STRADDLING = [(5e-4, 5e-4, 5e-4, 1e-4), (0.99e-3, 2.5e-4, 1e-6, 1e-4), (1.25e-4, 1.25e-4, 1.25e-4, 1e-4),
              (4.9e-4, 0.999e-3, 6.3e-4, 0.8e-4), (2e-5, 3.75e-4, 0.97e-3, 0.6e-4)]


@SCENARIO.implements("volume_fraction_holds_the_particle_volume")
def volume_fraction_holds_the_particle_volume(tmp_path, ncfd):
    # sum over cells of (1 - alpha_f) V_cell = sum of V_p (1e-12 relative, round-off) at every
    # exchange while the spheres move across cells, the processor boundary and cyclic patches.
    vp = sum(math.pi / 6 * s[3] ** 3 for s in STRADDLING)
    _, _, dat = run(tmp_path, STRADDLING, ncfd=ncfd, U=(0, 0, 0), two_way="no", nsteps=300,
                    velocity="velocity all set 0.3 -0.2 0.1")
    assert len(dat) == 31
    assert np.allclose(dat[:, 2], vp, rtol=1e-12, atol=0)


@SCENARIO.implements("volume_fraction_next_to_walls")
def volume_fraction_next_to_walls_keeps_the_sub_volumes_beyond_the_wall(tmp_path, ncfd):
    # A channel (walls at y = 0 and 1 mm): spheres reaching 20 um beyond a wall, whose outer
    # sub-points lie outside the mesh, which puts them in the centre's cell. The total is still
    # the particles' volume (1e-12), and the fluid at the wall is sampled from the no-slip wall
    # values (a sphere in the wall's cell sees less than the bulk flow).
    spheres = [(2.5e-4, 3e-5, 5e-4, 1e-4), (7.5e-4, 0.97e-3, 2.5e-4, 1e-4), (5e-4, 5e-4, 0.98e-3, 6e-5)]
    vp = sum(math.pi / 6 * s[3] ** 3 for s in spheres)
    out, fin, dat = run(tmp_path, spheres, ncfd=ncfd, U=(1, 0, 0), two_way="no", nsteps=100,
                        velocity="velocity all set 0.2 0 0.1", channel=True)
    assert np.allclose(dat[:, 2], vp, rtol=1e-12, atol=0)
    assert np.all(fin[:2, 4] < fin[2, 4])   # slower next to the walls


ALL_FORCES = "drag schiller_naumann lift_shear yes lift_rotation yes torque yes coeff_tol 0"


@SCENARIO.implements("local_sampling_is_whole_mesh_sampling")
def local_sampling_gives_the_whole_mesh_sampling(tmp_path, ncfd):
    # The default sampling (local: point values only at the particles' tet vertices and at the
    # coupled points, the vorticity only at the cells they read) against sampling full (every
    # point, fvc::curl(U) on the whole mesh): the same sums in the same order, so the same
    # trajectories to round-off (1e-13 relative). A two-way WALE channel (walls at y = 0 and 1 mm:
    # the wall vorticity from the patch's snGrad), cyclics in x and z, the processor boundary at
    # x = 0.5 mm with 2 CFD ranks, spheres straddling all of them; all fluid forces on (the shear
    # lift, rotation lift and torque read the vorticity).
    spheres = STRADDLING[:3] + [(7.5e-4, 0.97e-3, 2.5e-4, 1e-4), (2.5e-4, 3e-5, 5e-4, 1e-4)]
    kw = dict(ncfd=ncfd, U=(1, 0, 0), nsteps=100, velocity="velocity all set 0.2 0 0.1", channel=True,
              les=True, forces=ALL_FORCES)
    sample = "write_dump all custom sample.dump id " + " ".join(f"f_cpl[{k}]" for k in range(1, 8)) + \
        " modify sort id format float %.17g\n"
    out_local, local, _ = run(tmp_path / "local", spheres, extra=sample, **kw)
    out_full, full, _ = run(tmp_path / "full", spheres, props="sampling full;\n", extra=sample, **kw)
    assert "; sampling local" in out_local and "sampling the whole mesh" not in out_local   # local did run
    assert "; sampling full" in out_full
    s_local, s_full = (np.loadtxt(tmp_path / k / "sample.dump", skiprows=9) for k in ("local", "full"))
    np.testing.assert_allclose(s_local, s_full, rtol=1e-13, atol=1e-13 * np.abs(s_full[:, 4:7]).max())
    np.testing.assert_allclose(local[:, 1:7], full[:, 1:7], rtol=1e-13, atol=1e-18)
    assert np.abs(s_full[:, 4:7]).max() > 100.0   # a vorticity to compare (1/s: the wall's shear)


@SCENARIO.implements("vorticity_not_sampled_without_lift_or_torque")
def without_lift_or_torque_the_vorticity_is_not_sampled(tmp_path, sampling):
    # Drag only: no force reads omega_f, so the solver leaves the vorticity out (it says so) and
    # sends 0 for it. The first samples (run 0: the same field at the same positions) against a run
    # whose shear lift reads the vorticity: u_f and alpha_f bit for bit the same, omega_f 0 instead
    # of the wall's shear. The same WALE channel with walls, cyclics and straddling spheres as above.
    spheres = STRADDLING[:3] + [(7.5e-4, 0.97e-3, 2.5e-4, 1e-4), (2.5e-4, 3e-5, 5e-4, 1e-4)]
    props = "sampling full;\n" if sampling == "full" else ""
    kw = dict(U=(1, 0, 0), nsteps=0, channel=True, les=True, props=props)
    sample = "write_dump all custom sample.dump id " + " ".join(f"f_cpl[{k}]" for k in range(1, 8)) + \
        " modify sort id format float %.17g\n"
    drag = "drag bso lift_shear no lift_rotation no torque no"
    out = {}
    for name, forces in (("off", drag), ("on", drag.replace("lift_shear no", "lift_shear yes"))):
        out[name], _, _ = run(tmp_path / name, spheres, extra=sample, forces=forces, **kw)
    assert "the vorticity is not sampled" in out["off"] and "the vorticity is not sampled" not in out["on"]
    assert f"; sampling {sampling}" in out["off"] and "sampling the whole mesh" not in out["off"]
    s_off, s_on = (np.loadtxt(tmp_path / k / "sample.dump", skiprows=9) for k in ("off", "on"))
    assert np.array_equal(s_off[:, [0, 1, 2, 3, 7]], s_on[:, [0, 1, 2, 3, 7]])   # id, u_f, alpha_f
    assert np.all(s_off[:, 4:7] == 0.0)
    assert np.abs(s_on[:, 4:7]).max() > 100.0   # there was a vorticity to leave out (1/s)


@SCENARIO.implements("later_run_reading_unsampled_vorticity")
def a_later_run_that_reads_the_vorticity_the_solver_does_not_sample_is_an_error(tmp_path):
    # The solver is told at its start whether to sample the vorticity; a run of the same session
    # whose fluid/force now has a lift term would silently get omega_f = 0: an error instead.
    drag = "drag bso lift_shear no lift_rotation no torque no"
    later = ("unfix ff\nfix ff all fluid/force rho 1.2 mu 1.8e-5 field fix cpl drag bso lift_shear yes "
             "lift_rotation no torque no\nrun 10\n")
    with pytest.raises(RuntimeError, match="started without sampling the fluid vorticity"):
        run(tmp_path, STRADDLING[:2], U=(1, 0, 0), nsteps=10, forces=drag, extra=later)


@SCENARIO.implements("local_sampling_falls_back_for_another_gradient_scheme")
def local_sampling_falls_back_to_the_whole_mesh_for_another_gradient_scheme(tmp_path):
    # sampling local evaluates the Gauss linear gradient: with another curl(U) scheme the solver
    # samples the whole mesh instead, with a warning naming the scheme, and gives what sampling
    # full gives (bit for bit) in a WALE channel, where the vorticity is not zero.
    spheres = [(2.5e-4, 3e-5, 5e-4, 1e-4), (5e-4, 5e-4, 5e-4, 1e-4)]
    sample = "write_dump all custom sample.dump id " + " ".join(f"f_cpl[{k}]" for k in range(1, 8)) + \
        " modify sort id format float %.17g\n"
    kw = dict(U=(1, 0, 0), nsteps=20, forces=ALL_FORCES, grad="leastSquares", channel=True, les=True, extra=sample)
    out, _, _ = run(tmp_path / "default", spheres, **kw)
    assert "curl(U) the gradient scheme leastSquares" in out and "sampling the whole mesh" in out
    assert "; sampling full" in out
    out_full, _, _ = run(tmp_path / "full", spheres, props="sampling full;\n", **kw)
    assert "sampling the whole mesh" not in out_full
    fallback, full = (np.loadtxt(tmp_path / k / "sample.dump", skiprows=9) for k in ("default", "full"))
    np.testing.assert_array_equal(fallback, full)
    assert np.abs(full[:, 4:7]).max() > 100.0


@SCENARIO.implements("local_sampling_falls_back_at_constraint_patches")
def local_sampling_falls_back_to_the_whole_mesh_at_constraint_patches(tmp_path):
    # At a symmetry plane (or a wedge) the boundary gradient is transformed before its normal
    # part is corrected, which the local vorticity does not do: the whole mesh is sampled, with
    # a warning naming the patch.
    out, _, _ = run(tmp_path, [(5e-4, 5e-4, 5e-4, 1e-4)], U=(1, 0, 0), nsteps=20, forces=ALL_FORCES,
                    channel="symmetryPlane", les=True)
    assert "patch ylo is of the constraint type symmetryPlane" in out and "; sampling full" in out


# The lagged tests' forces: the shear lift and the torque read the vorticity, so the solver samples
# it; the spheres are so dense (1e20 kg/m^3) that neither moves them (displacements ~1e-25 m), and
# the samples of two runs are at the same places.
LAGGED_FORCES = dict(forces="drag none lift_shear yes lift_rotation no torque yes", rho_p=1e20)


@SCENARIO.implements("lagged_scheme_samples_one_cfd_step_old")
def lagged_scheme_gives_each_interval_the_field_one_cfd_step_old(tmp_path):
    # One-way, so the fluid's history is the same in both schemes: a WALE channel flow slowing
    # at its walls (U = 1 m/s at the start, no-slip at y = 0 and 1 mm), spheres at rest that the
    # lift and torque cannot move (LAGGED_FORCES). The lagged scheme's sample at the exchange of
    # step 100 is the field of CFD step 9, which the sequential scheme gives at step 90: the same
    # numbers, the vorticity included (1e-14), and not those of step 100 (the field did change).
    spheres = [(2.5e-4, 3e-5, 5e-4, 1e-4), (7.5e-4, 0.97e-3, 2.5e-4, 1e-4), (5e-4, 5e-4, 5e-4, 1e-4)]
    sample = "write_dump all custom sample.dump id " + " ".join(f"f_cpl[{k}]" for k in range(1, 8)) + \
        " modify sort id format float %.17g\n"
    kw = dict(U=(1, 0, 0), two_way="no", channel=True, les=True, extra=sample, **LAGGED_FORCES)
    out, _, _ = run(tmp_path / "lagged", spheres, nsteps=100, scheme="lagged", **kw)
    run(tmp_path / "seq90", spheres, nsteps=90, scheme="sequential", **kw)
    run(tmp_path / "seq100", spheres, nsteps=100, **kw)
    assert "lagged (each interval sees the field one CFD step old)" in out
    lag, s90, s100 = (np.loadtxt(tmp_path / k / "sample.dump", skiprows=9) for k in ("lagged", "seq90", "seq100"))
    np.testing.assert_allclose(lag, s90, rtol=1e-14, atol=1e-14)
    assert np.abs(s100[:, 1] - s90[:, 1]).max() > 1e-4 * np.abs(s90[:, 1]).max()
    assert np.abs(s90[:, 4:7]).max() > 100.0   # the vorticity was sampled (1/s: the walls' shear)


@SCENARIO.implements("lagged_sample_at_a_second_run_start")
def lagged_sample_at_a_second_run_start_is_the_field_before_the_last_step(tmp_path):
    # A LAMMPS run after another starts with a sample (no fluid step). Lagged, it must be the
    # field the unsplit run's interval gets, the one before the last step: after run 50 (5 CFD
    # steps) the start of the next run samples the field of CFD step 4, which the sequential scheme
    # gives at step 40 (1e-14), not that of step 5. The flow and forces of the lagged test above.
    spheres = [(2.5e-4, 3e-5, 5e-4, 1e-4), (7.5e-4, 0.97e-3, 2.5e-4, 1e-4), (5e-4, 5e-4, 5e-4, 1e-4)]
    sample = "write_dump all custom sample.dump id " + " ".join(f"f_cpl[{k}]" for k in range(1, 8)) + \
        " modify sort id format float %.17g\n"
    kw = dict(U=(1, 0, 0), two_way="no", channel=True, les=True, **LAGGED_FORCES)
    run(tmp_path / "lagged", spheres, nsteps=50, scheme="lagged", extra="run 0\n" + sample, **kw)
    run(tmp_path / "seq40", spheres, nsteps=40, extra=sample, **kw)
    run(tmp_path / "seq50", spheres, nsteps=50, extra=sample, **kw)
    lag, s40, s50 = (np.loadtxt(tmp_path / k / "sample.dump", skiprows=9) for k in ("lagged", "seq40", "seq50"))
    np.testing.assert_allclose(lag, s40, rtol=1e-14, atol=1e-14)
    assert np.abs(s50[:, 1] - s40[:, 1]).max() > 1e-4 * np.abs(s40[:, 1]).max()
    assert np.abs(s40[:, 4:7]).max() > 100.0


@SCENARIO.implements("unknown_coupling_scheme")
def unknown_coupling_scheme_is_an_error_naming_it(tmp_path):
    with pytest.raises(RuntimeError) as err:
        run(tmp_path, [(5e-4, 5e-4, 5e-4, 1e-4)], nsteps=10, scheme="overlapped")
    assert "scheme must be sequential or lagged, not 'overlapped'" in str(err.value)


@SCENARIO.implements("one_way_uniform_stream")
def one_way_uniform_stream_matches_the_prescribed_field(tmp_path):
    # A sphere at rest in the uniform stream U = 1 m/s of the mesh: the cell-point interpolation
    # of a uniform field is exact, so the trajectory equals the prescribed-field one (1e-10).
    s = [(3e-4, 4e-4, 6e-4, 2e-5)]
    _, fc, _ = run(tmp_path / "c", s, U=(1, 0, 0), two_way="no", nsteps=500)
    _, fp, _ = run(tmp_path / "p", s, prescribed=True, nsteps=500)
    assert fc[0, 4] == pytest.approx(fp[0, 4], rel=1e-10, abs=0)
    assert fc[0, 1] == pytest.approx(fp[0, 1], rel=1e-10, abs=0)
    assert fc[0, 4] > 0.1


@SCENARIO.implements("two_way_single_particle_follows_the_prescribed_history")
def two_way_single_particle_follows_the_prescribed_field_history(tmp_path):
    # The same with the feedback on: a 5 um sphere (tau_p = 0.19 ms) released at rest in the
    # 1 m/s stream, 5 tau_p. Its mass is 1.4e-4 of the box's fluid and 7 % of its cell's, so the
    # fluid it slows barely changes its history: its momentum at every exchange within 1 % of the
    # prescribed-field run's final value (0.5 % measured; the bound), yet not identical
    # (the feedback acts).
    s = [(3e-4, 4e-4, 6e-4, 5e-6)]
    _, fc, _ = run(tmp_path / "c", s, U=(1, 0, 0), two_way="yes", nsteps=960, dt=1e-6)
    _, fp, _ = run(tmp_path / "p", s, prescribed=True, nsteps=960, dt=1e-6)
    pc, pp = thermo(tmp_path / "c"), thermo(tmp_path / "p")
    assert sorted(pc) == sorted(pp) and len(pp) == 97
    diff = max(abs(pc[k][0] - pp[k][0]) for k in pp) / pp[960][0]
    assert 1e-6 < diff < 0.01
    assert fp[0, 4] > 0.99


@SCENARIO.implements("explicit_momentum_exchange_conserves_momentum")
def explicit_momentum_exchange_conserves_momentum(tmp_path, ncfd, scheme):
    # Spheres moving through fluid at rest in the closed periodic box, PIMPLE converged in each
    # step: the particles' momentum plus the fluid's rho_f sum(alpha_f U V) changes at every
    # exchange by exactly the logged pressure impulse on the particles' volume, to 1e-10 of the
    # initial momentum (round-off: 5e-16 measured). The fluid takes N dt F_avg, exactly what the
    # particles received. Model A (the paper's eqs. 1-2 and 7) gives -alpha_f grad p to the fluid
    # and no pressure force to the particles: that impulse, dt rho_f sum((1 - alpha_f) grad p V),
    # is the only momentum not conserved, and here it is 0.1 % of the total, so the check fails
    # if alpha_f were left out of any term. Euler in time: backward conserves
    # 1.5 P^n+1 - 2 P^n + 0.5 P^n-1, not the momentum P of one time level. The lagged scheme
    # (samples one CFD step old) hands over the same interval impulses: it conserves as exactly.
    _, _, dat = run(tmp_path, STRADDLING, ncfd=ncfd, nsteps=500, velocity="velocity all set 0.5 0.2 0",
                    pimple=CONVERGED, coupling="explicit", ddt="Euler", scheme=scheme)
    p = thermo(tmp_path)
    P0 = p[0]
    n = 0
    for r in dat:
        s = int(r[0])
        if s in p:
            n += 1
            for k in (0, 1):
                assert p[s][k] + r[6 + k] - r[9 + k] == pytest.approx(P0[k], rel=1e-10 * P0[0] / abs(P0[k]), abs=0), \
                    f"step {s}, component {k}"
    assert n == 51
    assert dat[-1, 6] > 0.01 * P0[0]                            # the fluid did take momentum
    assert abs(dat[-1, 9]) > 1e-4 * P0[0]                       # and the pressure impulse is resolved


@pytest.fixture(scope="module")
def wale_reference(tmp_path_factory):
    return run(tmp_path_factory.mktemp("ref"), STRADDLING, les=True, **DECOMPOSITION_RUN)


DECOMPOSITION_RUN = dict(nsteps=300, velocity="velocity all set 0.5 0.2 0")


@SCENARIO.implements("decompositions")
def decompositions_give_the_same_trajectories_and_fluid_energy(tmp_path, wale_reference, nprocs, ncfd):
    # The same two-way WALE run on DEM x CFD = 2x1, 1x2, 2x2 ranks against 1x1: particle
    # positions and velocities within 1e-8 relative and the fluid's kinetic energy at every
    # exchange within 1e-8 (the linear solvers' tolerances, 1e-12 on p and 1e-10 on U; a
    # decomposition changes the solver's iterations, not the discretisation).
    _, ref, ref_dat = wale_reference
    _, fin, dat = run(tmp_path, STRADDLING, ncfd=ncfd, nprocs=nprocs, les=True, **DECOMPOSITION_RUN)
    np.testing.assert_allclose(fin[:, 1:4], ref[:, 1:4], rtol=1e-8, atol=0)
    np.testing.assert_allclose(fin[:, 4:7], ref[:, 4:7], rtol=1e-8, atol=1e-12)
    assert ref_dat[-1, 12] > 0
    np.testing.assert_allclose(dat[:, 12], ref_dat[:, 12], rtol=1e-8, atol=0)


def stokes_lattice(rho_p=RHO_P, loading=1.0):
    # One sphere at the centre of each of the 512 cells, mass loading
    # rho_p phi / (rho_f alpha_f) = loading, alpha_f = 1 - phi.
    h = L / 8
    phi = loading * RHO_F / (rho_p + loading * RHO_F)
    d = (6 * phi / math.pi) ** (1 / 3) * h
    spheres = [((i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h, d) for i in range(8) for j in range(8) for k in range(8)]
    return spheres, theory.response_time(d, rho_p, MU)


@SCENARIO.implements("implicit_exchange_loses_momentum_first_order")
def implicit_momentum_exchange_loses_momentum_first_order_in_the_cfd_step(tmp_path, every):
    # Implicit coupling hands the fluid -K (U^{n+1} - <v>) = -F_avg - K (U^{n+1} - U^n): per CFD
    # step K dt_cfd dU less than the particles received. Summed over the run that is
    # K dt_cfd rho_f V dU_f = (loading dt_cfd / tau) x the momentum exchanged (K = loading/tau
    # here): the bound is 1.1 x that. (Explicit coupling is exact: the test above.) Euler in time,
    # as there: the momentum of one time level is what Euler conserves.
    spheres, tau = stokes_lattice()
    d = tmp_path / "run"
    _, fin, dat = run(d, spheres, dt=tau / 1000, every=every, nsteps=4000, velocity="velocity all set 0.1 0 0",
                      coupling="implicit", ddt="Euler")
    p = thermo(d)
    P0, last = p[0][0], int(dat[-1, 0])
    exchanged = P0 - p[last][0]
    drift = abs(p[last][0] + dat[-1, 6] - P0)
    assert exchanged > 0.4 * P0
    assert drift <= 1.1 * (every / 1000) * exchanged
    assert drift >= 0.5 * (every / 1000) * exchanged    # the error is the one derived, not luck


@SCENARIO.implements("implicit_coupling_stays_bounded")
def implicit_coupling_stays_bounded_where_explicit_is_unstable(tmp_path):
    # A CFD step of 2 tau at loading 1: the explicit exchange would amplify the slip by
    # |1 - (1 + loading) dt/tau| = 3 per step. The implicit one stays bounded: every fluid and
    # particle velocity stays within [0, v0] (no overshoot, no NaN) and the slip dies out, though
    # at this step it loses half the momentum (the first-order error above: use a CFD step << tau
    # for accuracy). The particles may speed up again after the first step: over 2 tau they relax
    # to the fluid velocity frozen at the exchange, below where the fluid then goes.
    spheres, tau = stokes_lattice()
    d = tmp_path / "run"
    _, fin, dat = run(d, spheres, dt=tau / 1000, every=2000, nsteps=8000, velocity="velocity all set 0.1 0 0",
                      coupling="implicit")
    p = thermo(d)
    m_total = RHO_P * math.pi / 6 * spheres[0][3] ** 3 * len(spheres)
    uf = dat[:, 6] / (RHO_F * (L**3 - dat[:, 2]))   # rho_f sum(alpha_f U V) / (rho_f alpha_f V)
    vp = np.array([p[s][0] / m_total for s in dat[:, 0].astype(int) if s in p])
    assert np.all(np.isfinite(fin[:, 4]))
    assert np.all((uf >= -1e-12) & (uf <= 0.1)) and np.all((vp >= 0) & (vp <= 0.1 + 1e-12))
    assert abs(vp[-1] - uf[-1]) < 1e-3 * 0.1


@SCENARIO.implements("unstable_explicit_step_is_warned_about")
def unstable_explicit_step_is_warned_about(tmp_path):
    # The lattice with explicit coupling at a CFD step of 2 tau, loading 1: K dt/alpha_f = 2 (K =
    # sum(k)/(rho_f V), the rate at which particles held in place take the fluid's momentum), so
    # the solver warns at the first step, naming the setting to change. (These particles are free:
    # over the step they relax towards the fluid, and with Euler the slip changes by
    # e^-2 - (1 - e^-2) = -0.73 a step; held ones would make it diverge. The warning is the safe
    # bound.)
    spheres, tau = stokes_lattice()
    out, _, _ = run(tmp_path, spheres, dt=tau / 1000, every=2000, nsteps=4000, velocity="velocity all set 0.1 0 0",
                    coupling="explicit")
    import re
    m = re.search(r"explicit momentum coupling: the CFD step times the particles' relaxation rate K/alpha_f "
                  r"reaches ([0-9.eE+-]+) \(> 1\)", out)
    assert m and float(m.group(1)) == pytest.approx(2.0, rel=0.01)
    assert "Use momentumCoupling implicit" in out


@SCENARIO.implements("two_way_stokes_relaxation")
def two_way_stokes_relaxation_on_the_mesh(tmp_path):
    # One sphere at the centre of each of the 512 cells, all moving at v0 through fluid at rest,
    # with rho_p = 10 rho_f and mass loading rho_p phi / (rho_f alpha_f) = 1 (phi = 1/11): the
    # fluid stays uniform, so in model A (fluid inertia rho_f alpha_f) the slip decays at
    # (1 + loading)/tau (fitted rate within 1 %: both phases relax towards each other) and both
    # phases end at the momentum-weighted mean v0 loading/(1 + loading) (1 %). Leaving alpha_f
    # out of the fluid's inertia would give the loading rho_p phi / rho_f = 0.91 instead: a rate
    # 4.5 % lower, which this test rejects.
    rho_p = 10 * RHO_F
    spheres, tau = stokes_lattice(rho_p, loading=1.0)
    d = spheres[0][3]
    dt, every, nsteps, v0 = tau / 1000, 5, 4000, 0.1
    _, fin, dat = run(tmp_path, spheres, dt=dt, every=every, nsteps=nsteps, velocity=f"velocity all set {v0} 0 0",
                      rho_p=rho_p, coupling="explicit")
    p = thermo(tmp_path)
    m_total = rho_p * math.pi / 6 * d**3 * len(spheres)
    alpha = 1 - dat[:, 2] / L**3
    assert np.allclose(alpha, 1 - 1 / 11, rtol=1e-12, atol=0)
    Mf = RHO_F * alpha[0] * L**3                      # the fluid's mass, rho_f alpha_f V
    t, slip = [], []
    for r in dat:
        s = int(r[0])
        if s in p and 0.1 * tau <= s * dt <= 2 * tau:
            t.append(s * dt)
            slip.append(p[s][0] / m_total - r[6] / Mf)
    rate = -np.polyfit(np.array(t), np.log(np.array(slip) / v0), 1)[0]
    loading = m_total / Mf
    assert loading == pytest.approx(1.0, rel=1e-12, abs=0)
    assert rate * tau == pytest.approx(1 + loading, rel=0.01, abs=0)
    mean = v0 * loading / (1 + loading)
    assert np.mean(fin[:, 4]) == pytest.approx(mean, rel=0.01, abs=0)
    assert dat[-1, 6] / Mf == pytest.approx(mean, rel=0.01, abs=0)


@SCENARIO.implements("solver_killed_mid_run")
def killing_lesdemfoam_mid_run_ends_lammps_with_a_clear_error(tmp_path):
    # SIGKILL to the solver after a few exchanges: LAMMPS exits non-zero, naming the cause, within
    # 30 s (the DEM side watches the solver's processes).
    import signal
    import subprocess
    import time
    case = make_case(tmp_path)
    text = INPUT.replace("${atoms}", atoms([(5e-4, 5e-4, 5e-4, 2e-5)])).replace("${field}", COUPLED)
    (tmp_path / "in.lmp").write_text(text)
    v = dict(px=1, dt=1e-5, every=10, nsteps=10**8, solver=LESDEMFOAM, ncfd=1, two_way="yes", rho_p=RHO_P)
    cmd = lammps.command("in.lmp", v)
    proc = subprocess.Popen(cmd, cwd=tmp_path, env=dict(foam.environment(), **lammps.MPI_ENV),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    dat = case / "jkrflow.dat"
    deadline = time.time() + 120
    while time.time() < deadline and (not dat.exists() or len(dat.read_text().splitlines()) < 5):
        time.sleep(0.05)
    pids = [p for p in subprocess.run(["pgrep", "-f", "lesDemFoam -case case"], capture_output=True,
                                      text=True).stdout.split()
            if pathlib.Path(f"/proc/{p}/cwd").resolve() == tmp_path.resolve()      # this test's solver,
            and pathlib.Path(f"/proc/{p}/comm").read_text().strip() == "lesDemFoam"]  # not its launcher
    assert pids, "lesDemFoam is not running"
    t0 = time.time()
    for pid in pids:
        os.kill(int(pid), signal.SIGKILL)
    out, _ = proc.communicate(timeout=60)
    assert time.time() - t0 < 30
    assert proc.returncode != 0
    # jkrflow-launch reports how the solver ended: the signal that killed it
    assert "solver rank 0 (pid" in out and "was ended by signal 9" in out + (tmp_path / "log.lammps").read_text()


@SCENARIO.implements("case_the_solver_cannot_read")
def a_case_the_solver_cannot_read_ends_lammps_at_once(tmp_path):
    # The solver shakes hands before it reads its case, so a case it cannot read (here: the LES
    # model's nut field is missing) ends the LAMMPS run within seconds naming the cause (not at the
    # 120 s timeout of the fix); OpenFOAM's own FOAM FATAL ERROR goes to the same terminal.
    import time
    t0 = time.time()
    with pytest.raises(RuntimeError) as err:
        run(tmp_path, [(5e-4, 5e-4, 5e-4, 2e-5)], les=True, nut=False, nsteps=100)
    assert time.time() - t0 < 30
    msg = str(err.value)
    # the error carries the solver's exit status and its own last lines (OpenFOAM's FATAL ERROR)
    assert "exited with status 1; its last lines on stderr" in msg and "waiting for answer to the setup" in msg
    assert "nut" in msg[msg.find("its last lines"):]


def _lone_particle(tmp_path, width, cells=24, d=1e-4, steps=None, ncfd=1, nsteps=20):
    # One sphere of d = 100 um in the periodic 1 mm box of cells^3 cells (24^3: 42 um cells, 2.4 per
    # diameter), the fluid streaming at 1 cm/s (Re ~ 0.03), BSO drag, two-way: the drag
    # coefficient k, the alpha_f it was computed at, and the slip.
    smoothing = "" if width is None else "smoothing { width %r; %s}\n" % (width, "" if steps is None else f"steps {steps}; ")
    extra = ('print "JKRFLOW_RESULT k $(F_ff[1][10]:%.17g) alpha $(F_cpl[1][7]:%.17g) '
             'w $(F_cpl[1][1]-vx[1]:%.17g)"\n')
    out, _, dat = run(tmp_path, [(5.1e-4, 4.9e-4, 5.05e-4, d)], U=(0.01, 0, 0), nsteps=nsteps, every=10,
                      forces="drag bso lift_shear no lift_rotation no torque no", props=smoothing,
                      extra=extra, mesh_cells=cells, ncfd=ncfd)
    r = lammps.results(out)
    return r, dat, out


@SCENARIO.implements("smoothing_gives_the_single_particle_drag")
def smoothing_gives_a_particle_larger_than_its_cells_its_single_particle_drag(tmp_path, ncfd):
    # Cells of 42 um against d_p = 100 um: the divided volume overfills the particle's cell (alpha_f
    # floored at alphaMin 0.05) and its drag is ~200 times the single-particle drag: the solver
    # warns once, naming smoothing. Smoothed with a
    # filter width of 5 d_p the particle samples alpha_f > 0.99 (where BSO takes its dilute branch,
    # F = 1 + 3 Re/8) and its drag coefficient k = 3 pi mu d alpha_f^2 F is within 5 % of the
    # single-particle Stokes drag 3 pi mu d (Re_p = 0.03: F - 1 = 1 %; the target). The
    # particle volume on the mesh is V_p to 1e-12 (round-off) at every exchange. On 2 CFD ranks
    # (the particle across the processor boundary, x = 0.5 mm) the same. (The default 3
    # backward-Euler steps: one step's kernel keeps more in the centre cell, 1.8 times the drag;
    # bench/smoothing.py. What this does not cover: the particle's own wake, spread over the
    # filter, slows the fluid it samples over ~30 CFD steps; the README's Smoothing.)
    vp = math.pi / 6 * 1e-4 ** 3
    stokes = 3 * math.pi * MU * 1e-4
    raw, _, raw_out = _lone_particle(tmp_path / "raw", None)
    assert raw["k"] / stokes > 10 and raw["alpha"] < 0.1
    assert raw_out.count("1 particles are larger than the cells that hold their centres") == 1   # warned once
    sm, dat, out = _lone_particle(tmp_path / "smooth", 5e-4, ncfd=ncfd)
    assert "smoothing { width 0.0005" in out
    assert sm["alpha"] > 0.99 and "larger than the cells" not in out
    assert sm["k"] / stokes == pytest.approx(1.0, abs=0.05)
    assert np.allclose(dat[:, 2], vp, rtol=1e-12, atol=0)
