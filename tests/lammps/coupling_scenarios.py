"""The scenarios of the LAMMPS-side coupling tests, in one list. Two files run them:
tests/lammps/test_coupling.py against the stand-in solver (tests/coupler/mixed_fluid_peer.cpp: a
well-mixed fluid of one velocity that speaks the whole protocol) and
tests/lammps/test_lesdemfoam_coupling.py against the OpenFOAM solver lesDemFoam. Each scenario
says which of the two it applies to, with the variants (parameters) each runs; one that applies
to one solver only says why. Each file implements its scenarios, one function per name
(`Registry.implements`), and parametrises one test over this list (`cases`); each file also
checks that what it implements is what the list gives it, so a scenario cannot be listed and
silently not run, nor run and not listed. What a scenario asserts, with its tolerance and where
the value comes from, is in its implementation.
"""
import dataclasses
import inspect

import pytest

STAND_IN = "stand-in"
LESDEMFOAM = "lesDemFoam"
SOLVERS = (STAND_IN, LESDEMFOAM)


@dataclasses.dataclass(frozen=True)
class Scenario:
    name: str
    what: str
    variants: dict            # solver -> list of parameter dicts (one dict per variant)
    only: str = ""            # for a scenario of one solver: why the other does not run it

    def __post_init__(self):
        assert set(self.variants) <= set(SOLVERS), self.name
        assert (len(self.variants) == 1) == bool(self.only), f"{self.name}: say why it is one solver's only"


ONE = [{}]


def _nc(*pairs):
    return [dict(nprocs=p, ncfd=c) for p, c in pairs]


SCENARIOS = [
    # --- both solvers
    Scenario("one_way_uniform_stream",
             "a sphere at rest in a uniform stream: the coupled trajectory is the prescribed-field one",
             {STAND_IN: ONE, LESDEMFOAM: ONE}),
    Scenario("two_way_stokes_relaxation",
             "spheres moving through fluid at rest, two-way: the slip decays at (1 + loading)/tau and both "
             "phases end at the momentum-weighted mean velocity",
             {STAND_IN: ONE, LESDEMFOAM: ONE}),
    Scenario("decompositions",
             "the same two-way run on DEM x CFD = 2x1, 1x2, 2x2 ranks as on 1x1",
             {STAND_IN: _nc((2, 1), (1, 2), (2, 2)), LESDEMFOAM: _nc((2, 1), (1, 2), (2, 2))}),
    Scenario("solver_killed_mid_run",
             "the solver ends mid-run: LAMMPS ends with an error naming how, within 30 s",
             {STAND_IN: ONE, LESDEMFOAM: ONE}),
    # --- the stand-in only
    Scenario("exponential_drag_impulse",
             "exponential drag integration at dt = 5 tau_p hands the fluid exactly the particles' impulse",
             {STAND_IN: [dict(nprocs=1), dict(nprocs=2)]},
             only="a DEM-side scheme; the stand-in's exactly known fluid shows the impulse to round-off"),
    Scenario("solver_dies_before_it_joins",
             "a solver that exits before MPI_Init ends the run within 10 s with its status and last lines",
             {STAND_IN: [dict(nprocs=1), dict(nprocs=2)]},
             only="the solver is a shell script that fails at once; no CFD solver is run"),
    Scenario("environment_file_is_sourced",
             "'environment FILE' is sourced before the solver starts",
             {STAND_IN: ONE}, only="a script around the stand-in checks the variable the file sets"),
    Scenario("unreadable_environment_file",
             "an environment file that cannot be read is named",
             {STAND_IN: ONE}, only="fails before any solver starts"),
    Scenario("wrong_solver_path",
             "a solver path that does not exist is named",
             {STAND_IN: ONE}, only="fails before any solver starts"),
    Scenario("protocol_mismatch",
             "a solver speaking another protocol version is a clear error",
             {STAND_IN: ONE}, only="the stand-in's --protocol makes the mismatch; lesDemFoam speaks the current one"),
    Scenario("refused_setup",
             "a solver that refuses the setup has its reason printed by LAMMPS",
             {STAND_IN: ONE}, only="the stand-in's --refuse makes the refusal"),
    Scenario("solver_arguments_follow_the_template",
             "the words fix cfd/couple appends to the solver's follow arg_template, lesDemFoam's by default",
             {STAND_IN: ONE}, only="a stand-in script prints the words it gets; lesDemFoam starts with the default"),
    Scenario("particle_outside_the_mesh",
             "a particle outside the solver's sub-domains is named",
             {STAND_IN: ONE}, only="the stand-in's --shrink makes sub-domains that leave particles out"),
    Scenario("lammps_error_after_a_coupled_run",
             "an input error after a coupled run stops the solver (no hang, no orphan)",
             {STAND_IN: ONE}, only="the stand-in's fluid log counts the exchanges the solver made"),
    Scenario("runs_that_split_an_interval",
             "a run boundary inside an exchange interval still hands over exactly the impulse",
             {STAND_IN: ONE},
             only="the stand-in's exact momentum budget; lesDemFoam's run boundaries: test_lesdemfoam_settings.py"),
    Scenario("time_step_change_while_coupled",
             "changing the time step between coupled runs is an error",
             {STAND_IN: ONE}, only="a DEM-side check; the solver takes no part"),
    # --- lesDemFoam only: the mesh, the fluid solver and its settings
    Scenario("volume_fraction_holds_the_particle_volume",
             "the divided particle volume on the mesh is the particles' volume",
             {LESDEMFOAM: [dict(ncfd=1), dict(ncfd=2)]}, only="the stand-in has no mesh"),
    Scenario("volume_fraction_next_to_walls",
             "next to walls the volume beyond the wall stays in the mesh, and the wall slows the fluid sampled",
             {LESDEMFOAM: [dict(ncfd=1), dict(ncfd=2)]}, only="the stand-in has no mesh"),
    Scenario("local_sampling_is_whole_mesh_sampling",
             "sampling local gives what sampling full gives",
             {LESDEMFOAM: [dict(ncfd=1), dict(ncfd=2)]}, only="a sampling option of lesDemFoam"),
    Scenario("vorticity_not_sampled_without_lift_or_torque",
             "drag only: the solver leaves the vorticity out",
             {LESDEMFOAM: [dict(sampling="local"), dict(sampling="full")]},
             only="the stand-in sends no vorticity"),
    Scenario("later_run_reading_unsampled_vorticity",
             "a later run whose forces read the vorticity the solver does not sample is an error",
             {LESDEMFOAM: ONE}, only="the stand-in sends no vorticity"),
    Scenario("local_sampling_falls_back_for_another_gradient_scheme",
             "another curl(U) scheme: the whole mesh is sampled, with a warning",
             {LESDEMFOAM: ONE}, only="an OpenFOAM scheme setting"),
    Scenario("local_sampling_falls_back_at_constraint_patches",
             "a symmetry plane: the whole mesh is sampled, with a warning",
             {LESDEMFOAM: ONE}, only="an OpenFOAM patch type"),
    Scenario("lagged_scheme_samples_one_cfd_step_old",
             "the lagged scheme's sample is the field one CFD step old",
             {LESDEMFOAM: ONE}, only="needs a fluid that changes on its own (a channel flow slowing at its walls)"),
    Scenario("lagged_sample_at_a_second_run_start",
             "lagged, the sample at a second run's start is the field before the last step",
             {LESDEMFOAM: ONE}, only="needs a fluid that changes on its own"),
    Scenario("unknown_coupling_scheme",
             "an unknown coupling scheme is an error naming it",
             {LESDEMFOAM: ONE}, only="the scheme is read from the case by lesDemFoam"),
    Scenario("two_way_single_particle_follows_the_prescribed_history",
             "two-way, a light sphere in a stream follows the prescribed-field history within 1 %",
             {LESDEMFOAM: ONE}, only="the stand-in's fluid is one velocity for the whole box: no local feedback"),
    Scenario("explicit_momentum_exchange_conserves_momentum",
             "explicit coupling conserves the momentum of particles and fluid up to the pressure impulse",
             {LESDEMFOAM: [dict(ncfd=1, scheme="sequential"), dict(ncfd=2, scheme="sequential"),
                           dict(ncfd=2, scheme="lagged")]},
             only="the stand-in's momentum budget is checked in two_way_stokes_relaxation and the impulse scenarios"),
    Scenario("implicit_exchange_loses_momentum_first_order",
             "implicit coupling loses momentum first-order in the CFD step, as derived",
             {LESDEMFOAM: [dict(every=5), dict(every=50)]}, only="momentumCoupling is lesDemFoam's"),
    Scenario("implicit_coupling_stays_bounded",
             "implicit coupling stays bounded where explicit is unstable",
             {LESDEMFOAM: ONE}, only="momentumCoupling is lesDemFoam's"),
    Scenario("unstable_explicit_step_is_warned_about",
             "an explicit CFD step beyond the stability bound is warned about",
             {LESDEMFOAM: ONE}, only="lesDemFoam's warning"),
    Scenario("case_the_solver_cannot_read",
             "a case the solver cannot read ends LAMMPS at once with the solver's message",
             {LESDEMFOAM: ONE}, only="the stand-in reads no case"),
    Scenario("smoothing_gives_the_single_particle_drag",
             "smoothing gives a particle larger than its cells its single-particle drag",
             {LESDEMFOAM: [dict(ncfd=1), dict(ncfd=2)]}, only="the stand-in has no mesh"),
]
assert len({s.name for s in SCENARIOS}) == len(SCENARIOS), "scenario names must be unique"


def names(solver):
    return {s.name for s in SCENARIOS if solver in s.variants}


def cases(solver):
    """pytest parameters: one per scenario variant that applies to solver, with ids such as
    'decompositions-nprocs2-ncfd1'."""
    out = []
    for s in SCENARIOS:
        for params in s.variants.get(solver, []):
            tail = "".join(f"-{k}{v}" for k, v in params.items())
            out.append(pytest.param(s.name, params, id=s.name + tail))
    return out


class Registry:
    """A test file's implementations of the scenarios: name -> function."""

    def __init__(self, solver):
        self.solver, self.functions = solver, {}

    def implements(self, name):
        def register(function):
            assert name not in self.functions, f"{name} implemented twice"
            self.functions[name] = function
            return function
        return register

    def run(self, name, params, request):
        """Call the implementation with the variant's parameters; its other arguments are pytest
        fixtures (tmp_path, module fixtures)."""
        function = self.functions[name]
        kwargs = dict(params)
        for arg in inspect.signature(function).parameters:
            if arg not in kwargs:
                kwargs[arg] = request.getfixturevalue(arg)
        function(**kwargs)

    def check_listed(self):
        listed = names(self.solver)
        assert set(self.functions) == listed, (
            f"implemented here but not listed for {self.solver}: {sorted(set(self.functions) - listed)}; "
            f"listed but not implemented: {sorted(listed - set(self.functions))}")
