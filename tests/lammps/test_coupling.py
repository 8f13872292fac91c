"""fix cfd/couple against a stand-in CFD solver (tests/coupler/mixed_fluid_peer.cpp: a well-mixed
fluid of one velocity that speaks the whole protocol): the LAMMPS side of the coupling, the
protocol, the M x N routing and the faults, without OpenFOAM. The scenarios are those of
coupling_scenarios.py for the stand-in: the ones shared with lesDemFoam (test_lesdemfoam_coupling.py)
and those only a stand-in can play (a refusing, crashing or out-of-date solver)."""
import math
import os
import pathlib
import subprocess
import time

import numpy as np
import pytest

import coupling_scenarios
from jkrflow import lammps, theory

PEER = os.environ.get("JKRFLOW_MIXED_FLUID", "")
pytestmark = pytest.mark.skipif(not PEER, reason="JKRFLOW_MIXED_FLUID (the stand-in solver) not set")

# The scenarios of coupling_scenarios.SCENARIOS that apply to the stand-in: each implemented below by
# a function registered under its name, run by test_scenario with each variant's parameters.
SCENARIO = coupling_scenarios.Registry(coupling_scenarios.STAND_IN)


@pytest.mark.parametrize("name,params", coupling_scenarios.cases(coupling_scenarios.STAND_IN))
def test_scenario(name, params, request):
    SCENARIO.run(name, params, request)


def test_the_implemented_scenarios_are_the_listed_ones():
    SCENARIO.check_listed()


D, RHO_P, RHO_F, MU = 1.0e-5, 2500.0, 1.2, 1.8e-5
TAU = theory.response_time(D, RHO_P, MU)

HEAD = lammps.preamble("0 ${L} 0 ${L} 0 ${L}", "p p p", processors="${px} 1 1") + """
${atoms}
set         type 1 diameter {D}
set         type 1 density {RHO_P}
neighbor    1e-6 bin
neigh_modify binsize ${bin}
atom_modify sort 0 0
pair_style  jkr/rolling
pair_coeff  * * E 1e8 nu 0.3 e 0.5 mu 0.3 gamma 0.0
""".replace("{D}", str(D)).replace("{RHO_P}", str(RHO_P))

COUPLED = HEAD + """
fix         cpl all cfd/couple every ${every} solver ${peer} args ${nargs} ${peerargs} nprocs ${ncfd} force ff &
            two_way ${two_way} timeout 30
fix         ff all fluid/force rho {RHO_F} mu {MU} field fix cpl drag stokes lift_shear no lift_rotation no torque no
""".replace("{RHO_F}", str(RHO_F)).replace("{MU}", str(MU))

PRESCRIBED = HEAD + """
fix         ff all fluid/force rho {RHO_F} mu {MU} field uniform ${U} 0 0 alpha ${alpha} drag stokes &
            lift_shear no lift_rotation no torque no
""".replace("{RHO_F}", str(RHO_F)).replace("{MU}", str(MU))

TAIL = """
fix         integrate all nve/sphere
timestep    ${dt}
variable    pmx atom mass*vx
compute     p all reduce sum v_pmx
thermo_style custom step c_p
thermo_modify format float %.17g
thermo      ${every}
run         ${nsteps}
write_dump  all custom final.dump id x y z vx vy vz modify sort id format float %.17g
"""


def atoms(positions):
    return "\n".join(f"create_atoms 1 single {x!r} {y!r} {z!r}" for x, y, z in positions)


def coupled(tmp_path, positions, L, peerargs="", ncfd=1, nprocs=1, every=10, two_way="yes", dt=TAU / 1000,
            nsteps=2000, extra="", set_v="", terms=""):
    args = peerargs.split()
    v = dict(L=L, bin=L / 4, peer=PEER, nargs=len(args),
             peerargs=" ".join(args) if args else "", ncfd=ncfd, every=every, two_way=two_way, dt=dt,
             nsteps=nsteps, px=nprocs)
    text = (COUPLED + extra + TAIL).replace("${atoms}", atoms(positions) + "\n" + set_v)
    text = text.replace("torque no\n", f"torque no {terms}\n", 1)
    if not args:
        text = text.replace("args ${nargs} ${peerargs} ", "")
        del v["nargs"], v["peerargs"]
    out = lammps.run(text, tmp_path, v, nprocs=nprocs, timeout=300)
    return out, np.loadtxt(tmp_path / "final.dump", skiprows=9)


def thermo_rows(out):
    rows = []
    for line in out.split("Loop time")[0].splitlines():
        w = line.split()
        if len(w) == 2 and w[0].isdigit():
            rows.append((int(w[0]), float(w[1])))
    return rows


@SCENARIO.implements("one_way_uniform_stream")
def one_way_uniform_stream_matches_the_prescribed_field(tmp_path):
    # One sphere at rest in a uniform stream U = 1 m/s: the coupled fluid sample (u_f from the
    # solver, alpha_f = 1 - V_p/V_box) gives the same trajectory as fix fluid/force with the
    # same field prescribed, to round-off (1e-12 relative), over 2.6 tau.
    L = 1e-3
    alpha = 1.0 - math.pi / 6 * D**3 / L**3
    pos = [(5e-4, 5e-4, 5e-4)]
    out_c, fin_c = coupled(tmp_path / "c", pos, L, peerargs="--U 1.0 0 0", two_way="no")
    out_p = lammps.run((PRESCRIBED + TAIL).replace("${atoms}", atoms(pos)), tmp_path / "p", dict(L=L, bin=L / 4, U=1.0,
                                                                alpha=repr(alpha), dt=TAU / 1000, nsteps=2000,
                                                                every=10, px=1))
    fin_p = np.loadtxt(tmp_path / "p" / "final.dump", skiprows=9)
    assert fin_c[4] == pytest.approx(fin_p[4], rel=1e-12, abs=0)
    assert fin_c[1] == pytest.approx(fin_p[1], rel=1e-12, abs=0)
    # and it is the Stokes relaxation v = U (1 - exp(-t/tau)), to the first-order error of a drag
    # evaluated at the half-step velocity of velocity Verlet: ~ (t/tau) e^(-t/tau) dt/(2 tau) = 1.4e-4
    assert fin_c[4] == pytest.approx(1.0 - math.exp(-2.0), rel=3e-4, abs=0)


def slab_positions(n, L, seed=3):
    rng = np.random.default_rng(seed)
    cells = rng.permutation(64)[:n]
    return [((i % 4 + 0.5) * L / 4, ((i // 4) % 4 + 0.5) * L / 4, (i // 16 + 0.5) * L / 4) for i in cells]


def two_way_box(n=16, loading=1.0):
    # The box holding n spheres at mass loading rho_p phi / (rho_f alpha_f) = loading.
    vp = math.pi / 6 * D**3
    # rho_p n vp / (rho_f (V - n vp)) = loading  ->  V = n vp (1 + rho_p / (rho_f loading))
    V = n * vp * (1.0 + RHO_P / (RHO_F * loading))
    return V ** (1.0 / 3.0)


@SCENARIO.implements("two_way_stokes_relaxation")
def two_way_stokes_relaxation_rate_and_final_velocity(tmp_path):
    # 16 spheres moving at v0 through fluid at rest in a closed periodic box, mass loading 1: the
    # slip decays as exp(-(1 + loading) t / tau) (the fitted rate within 1 %) and both phases end
    # at the momentum-weighted mean v0 loading / (1 + loading) (within 1 % after 4 tau, where the
    # slip is 0.03 % of v0); total momentum (particles + fluid) is
    # conserved to 1e-10 relative at every exchange (the fluid takes N dt F_avg, exactly what the
    # particles received).
    n, loading, v0 = 16, 1.0, 0.1
    L = two_way_box(n, loading)
    dt, every, nsteps = TAU / 2000, 10, 8000        # CFD step tau/200, run 4 tau
    log = tmp_path / "fluid.log"
    out, fin = coupled(tmp_path, slab_positions(n, L), L, peerargs=f"--log {log}", every=every, dt=dt,
                       nsteps=nsteps, set_v=f"velocity all set {v0} 0 0")
    fluid = np.loadtxt(log)
    Vf = L**3 - n * math.pi / 6 * D**3
    m = theory.sphere_mass(D, RHO_P)
    Pf = RHO_F * Vf * fluid[:, 1]
    rows = dict(thermo_rows(out))
    P0 = n * m * v0
    steps = fluid[:, 0].astype(int)
    for s, pf in zip(steps, Pf):
        if s in rows:
            assert rows[s] + pf == pytest.approx(P0, rel=1e-10, abs=0), f"step {s}"
    # The decay rate: a least-squares fit of ln(slip) against t over the exchanges in 0.1..2 tau.
    t, slip = [], []
    for s, uf in zip(steps, fluid[:, 1]):
        if s in rows and 0.1 * TAU <= s * dt <= 2 * TAU:
            t.append(s * dt)
            slip.append(rows[s] / (n * m) - uf)
    rate = -np.polyfit(np.array(t), np.log(np.array(slip) / v0), 1)[0]
    assert rate * TAU == pytest.approx(1 + loading, rel=0.01, abs=0)
    up, uf = np.mean(fin[:, 4]), fluid[-1, 1]
    mean = v0 * loading / (1 + loading)
    assert up == pytest.approx(mean, rel=0.01, abs=0) and uf == pytest.approx(mean, rel=0.01, abs=0)


@SCENARIO.implements("exponential_drag_impulse")
def exponential_drag_at_five_response_times_hands_over_exactly_the_impulse(tmp_path, nprocs):
    # drag_integration exponential at dt = 5 tau_p (the explicit scheme is refused there), mass
    # loading 0.05, an exchange every 2 steps, on 1 and 2 DEM ranks: total momentum (particles +
    # fluid) is conserved to
    # 1e-10 relative at every exchange, and both phases end at the momentum-weighted mean
    # v0 loading/(1 + loading) (to 1e-6: the slip shrinks by about the loading per exchange).
    # (The stand-in fluid is explicit, so a loading near 1 would swap the two phases' velocities
    # every exchange: that is the fluid side's limit, lesDemFoam's implicit exchange has none.)
    n, loading, v0 = 16, 0.05, 0.1
    L = two_way_box(n, loading)
    dt, every, nsteps = 5 * TAU, 2, 40
    log = tmp_path / "fluid.log"
    out, fin = coupled(tmp_path, slab_positions(n, L), L, peerargs=f"--log {log}", every=every, dt=dt,
                       nsteps=nsteps, set_v=f"velocity all set {v0} 0 0", terms="drag_integration exponential",
                       nprocs=nprocs)
    assert "drag integrated exponentially" in out
    fluid = np.loadtxt(log)
    Vf = L**3 - n * math.pi / 6 * D**3
    m = theory.sphere_mass(D, RHO_P)
    rows = dict(thermo_rows(out))
    P0 = n * m * v0
    checked = 0
    for s, uf in zip(fluid[:, 0].astype(int), fluid[:, 1]):
        if s in rows:
            assert rows[s] + RHO_F * Vf * uf == pytest.approx(P0, rel=1e-10, abs=0), f"step {s}"
            checked += 1
    assert checked >= nsteps // every
    mean = v0 * loading / (1 + loading)
    assert np.mean(fin[:, 4]) == pytest.approx(mean, rel=1e-6, abs=0)
    assert fluid[-1, 1] == pytest.approx(mean, rel=1e-6, abs=0)


@SCENARIO.implements("decompositions")
def decompositions_give_the_same_trajectories(tmp_path, nprocs, ncfd):
    # The same two-way run on DEM x CFD = 1x1 and on 2x1, 1x2, 2x2: the same final positions and
    # velocities (1e-12: only the order of the CFD side's force sums differs).
    n = 16
    L = two_way_box(n, 1.0)
    kw = dict(every=10, dt=TAU / 2000, nsteps=1000, set_v="velocity all set 0.1 0.05 0 sum no")
    _, ref = coupled(tmp_path / "ref", slab_positions(n, L), L, **kw)
    _, fin = coupled(tmp_path / "run", slab_positions(n, L), L, ncfd=ncfd, nprocs=nprocs, **kw)
    np.testing.assert_allclose(fin[:, 1:], ref[:, 1:], rtol=1e-12, atol=1e-18)


def run_failing(tmp_path, peerargs, solver=None, extra_after="", nsteps=2000, timeout=60, nprocs=1, fix_extra=""):
    """Run a coupled input expected to fail; returns (returncode, output, seconds)."""
    args = peerargs.split()
    text = (COUPLED + TAIL + extra_after).replace("${peer}", solver or PEER).replace(
        "${atoms}", atoms([(5e-4, 5e-4, 5e-4)])).replace("timeout 30", "timeout 30" + fix_extra)
    v = dict(L=1e-3, bin=2.5e-4, nargs=len(args), peerargs=" ".join(args),
             ncfd=1, every=10, two_way="yes", dt=TAU / 1000, nsteps=nsteps, px=nprocs)
    if not args:
        text = text.replace("args ${nargs} ${peerargs} ", "")
        del v["nargs"], v["peerargs"]
    tmp_path.mkdir(parents=True, exist_ok=True)
    (tmp_path / "in.lmp").write_text(text)
    cmd = lammps.command("in.lmp", v, nprocs=nprocs)
    t0 = time.time()
    p = subprocess.run(cmd, cwd=tmp_path, env=dict(os.environ, **lammps.MPI_ENV), capture_output=True, text=True,
                       timeout=timeout)
    log = (tmp_path / "log.lammps").read_text(errors="replace") if (tmp_path / "log.lammps").exists() else ""
    return p.returncode, p.stdout + p.stderr + log, time.time() - t0


@SCENARIO.implements("solver_killed_mid_run")
def solver_killed_mid_run_ends_lammps_with_a_clear_error(tmp_path):
    rc, out, secs = run_failing(tmp_path, "--crash-after 20")
    assert rc != 0
    assert "solver rank 0 (pid" in out and "exited with status 3" in out
    assert secs < 30


def script(path, text):
    path.write_text("#!/bin/sh\n" + text)
    path.chmod(0o755)
    return str(path)


@SCENARIO.implements("solver_dies_before_it_joins")
def solver_that_dies_before_it_joins_ends_lammps_within_10_s(tmp_path, nprocs):
    # A solver that exits before MPI_Init leaves MPI_Comm_spawn waiting for good (here until the
    # fix's 30 s timeout). jkrflow-launch reports its end, and the run ends within 10 s with the
    # solver's exit status and its last stderr lines, on 1 and 2 LAMMPS ranks.
    solver = script(tmp_path / "dies.sh", "echo 'stand-in: cannot start: the licence file is missing' >&2\nexit 7\n")
    rc, out, secs = run_failing(tmp_path, "", solver=solver, nprocs=nprocs)
    assert rc != 0
    assert secs < 10, out
    assert "ended before it joined the run" in out and "exited with status 7" in out
    assert "the licence file is missing" in out[out.find("its last lines"):]


@SCENARIO.implements("environment_file_is_sourced")
def environment_file_is_sourced_before_the_solver_starts(tmp_path):
    # 'environment FILE': the launcher sources FILE in bash first, so the solver sees what it sets
    # (OpenFOAM's bashrc in a pipe case); without it this solver refuses to start, naming why.
    solver = script(tmp_path / "needs_env.sh", '[ "$JKRFLOW_TEST_MARK" = sourced ] || '
                    '{ echo "needs_env: JKRFLOW_TEST_MARK is not set" >&2; exit 5; }\nexec ' + PEER + ' "$@"\n')
    env_file = tmp_path / "env.sh"
    env_file.write_text("export JKRFLOW_TEST_MARK=sourced\n")
    rc, out, _ = run_failing(tmp_path / "with", "", solver=solver, nsteps=20, fix_extra=f" environment {env_file}")
    assert rc == 0, out
    rc, out, secs = run_failing(tmp_path / "without", "", solver=solver, nsteps=20)
    assert rc != 0 and secs < 10
    assert "exited with status 5" in out and "JKRFLOW_TEST_MARK is not set" in out


@SCENARIO.implements("unreadable_environment_file")
def unreadable_environment_file_is_named(tmp_path):
    rc, out, _ = run_failing(tmp_path, "", fix_extra=" environment /nonexistent/bashrc")
    assert rc != 0
    assert "environment file '/nonexistent/bashrc' cannot be read" in out


@SCENARIO.implements("wrong_solver_path")
def wrong_solver_path_is_named(tmp_path):
    rc, out, _ = run_failing(tmp_path, "", solver="/nonexistent/lesDemFoam")
    assert rc != 0
    assert "solver '/nonexistent/lesDemFoam' not found or not executable" in out


@SCENARIO.implements("protocol_mismatch")
def protocol_mismatch_is_a_clear_error(tmp_path):
    rc, out, _ = run_failing(tmp_path, "--protocol 99")
    assert rc != 0
    assert "protocol version mismatch" in out and "v99" in out


@SCENARIO.implements("refused_setup")
def refused_setup_gives_the_solvers_reason(tmp_path):
    rc, out, _ = run_failing(tmp_path, "--refuse fluid_density_differs")
    assert rc != 0
    assert "the CFD solver refused the setup: fluid_density_differs" in out


@SCENARIO.implements("solver_arguments_follow_the_template")
def solver_arguments_follow_the_template(tmp_path):
    # The words fix cfd/couple appends to the solver's: by default lesDemFoam's "-case DIR"
    # (with a case folder), "-parallel" (more than one CFD rank) and "-coupled"; arg_template gives
    # another solver its own form (the stand-in's --refuse carries the expanded words back), and a
    # [ ] group whose placeholder has no value is left out.
    solver = script(tmp_path / "args.sh", 'echo "solver args: $*" >&2\nexit 9\n')
    for name, extra, words in (("serial", " case cdir", "-case cdir -coupled"),
                               ("parallel", " case cdir nprocs 2", "-case cdir -parallel -coupled"),
                               ("nocase", "", "-coupled")):
        rc, out, _ = run_failing(tmp_path / name, "", solver=solver, fix_extra=extra)
        assert rc != 0 and f"solver args: {words}\n" in out, out
    rc, out, _ = run_failing(tmp_path / "template", "", fix_extra=' case cdir arg_template '
                             '"--refuse case={case},ranks={nprocs} {parallel} [--refuse parallel{parallel}] -coupled"')
    assert rc != 0 and "the CFD solver refused the setup: case=cdir,ranks=1" in out, out


@SCENARIO.implements("particle_outside_the_mesh")
def particle_outside_the_mesh_is_named(tmp_path):
    # The solver's sub-domains cover only the middle 40 % of the box in y: the sphere at
    # y = 5e-4 is inside, but one at y = 9e-5 is not.
    text_atoms = atoms([(5e-4, 5e-4, 5e-4), (5e-4, 9e-5, 5e-4)])
    args = "--shrink 0.4".split()
    text = (COUPLED + TAIL).replace("${atoms}", text_atoms)
    v = dict(L=1e-3, bin=2.5e-4, peer=PEER, nargs=2, peerargs=" ".join(args), ncfd=1, every=10,
             two_way="yes", dt=TAU / 1000, nsteps=100, px=1)
    with pytest.raises(RuntimeError, match=r"atom 2 at \(0.0005, 9e-05, 0.0005\) is outside the CFD mesh"):
        lammps.run(text, tmp_path, v)


@SCENARIO.implements("lammps_error_after_a_coupled_run")
def lammps_error_after_a_coupled_run_stops_the_solver(tmp_path):
    # An input error after a coupled run: LAMMPS exits with its error, and the solver is told to
    # stop at MPI_Finalize (no hang, no orphan).
    log = tmp_path / "fluid.log"
    rc, out, secs = run_failing(tmp_path, f"--log {log}", extra_after="bogus_command\n", nsteps=100)
    assert rc != 0
    assert "Unknown command: bogus_command" in out
    assert secs < 30
    assert len(np.atleast_2d(np.loadtxt(log))) == 11   # the sample at setup + 10 steps


@SCENARIO.implements("runs_that_split_an_interval")
def runs_that_split_an_interval_still_hand_over_exactly_the_impulse(tmp_path):
    # A run of 155 steps with an exchange every 10, then a second run from step 155: the interval
    # across the run boundary (150 to 160) is whole, its average spanning both runs. Momentum
    # (particles + fluid) stays constant to 1e-10 at every exchange of both runs. (A coupled run
    # must start at a multiple of N: tests/lammps/test_lesdemfoam_settings.py.)
    n = 16
    L = two_way_box(n, 1.0)
    log = tmp_path / "fluid.log"
    text = (COUPLED + TAIL).replace("${atoms}", atoms(slab_positions(n, L)) + "\nvelocity all set 0.1 0 0")
    text = text.replace("run         ${nsteps}", "run         155\nrun         245")
    v = dict(L=L, bin=L / 4, peer=PEER, nargs=2, peerargs=f"--log {log}", ncfd=1, every=10, two_way="yes",
             dt=TAU / 2000, nsteps=0, px=1)
    lammps.run(text, tmp_path, v)
    fluid = np.loadtxt(log)
    m = theory.sphere_mass(D, RHO_P)
    Vf = L**3 - n * math.pi / 6 * D**3
    rows = {}
    for line in (tmp_path / "log.lammps").read_text().splitlines():
        w = line.split()
        if len(w) == 2 and w[0].isdigit():
            rows[int(w[0])] = float(w[1])
    P0 = n * m * 0.1
    checked = 0
    for s, u in zip(fluid[:, 0].astype(int), fluid[:, 1]):
        if s in rows and s % 10 == 0:
            assert rows[s] + RHO_F * Vf * u == pytest.approx(P0, rel=1e-10, abs=0), f"step {s}"
            checked += 1
    assert checked >= 30


@SCENARIO.implements("time_step_change_while_coupled")
def changing_the_time_step_while_coupled_is_an_error(tmp_path):
    rc, out, _ = run_failing(tmp_path, "", extra_after="timestep 1e-7\nrun 10\n", nsteps=20)
    assert rc != 0
    assert "the time step changed from" in out and "keep the time step while coupled" in out
