"""Bad input to the LAMMPS styles of the plugin, one case each: the run stops with an error (or
warns) naming the parameter or the cause. The cases of the other components (the CFD side's
demCouplingProperties, the case generator, the coupler) and those tested beside their feature are
listed with these in doc/bad_input.md; tests/docs checks that every message that table quotes is
asserted by a test."""
import pytest

from jkrflow import lammps

# Two spheres apart in a small box, everything the styles need; each case replaces one line.
BASE = lammps.preamble(boundary="p p f") + """
read_data   atoms.data
neighbor    1e-6 bin
PAIR_STYLE
PAIR_COEFF
WALL
FLUID
COMPUTE
OUT
SET_EXTRA
fix         integrate all nve/sphere
timestep    1e-8
run         2
"""
LINES = {
    "PAIR_STYLE": "pair_style  jkr/rolling",
    "PAIR_COEFF": "pair_coeff  * * E 1e8 nu 0.3 e 0.5 mu 0.3 gamma 0.01 hysteresis 0.5",
    "WALL": "fix         wall all wall/jkr E 1e8 nu 0.3 e 0.5 mu 0.3 gamma 0.01 hysteresis 0.5 zplane 0.0 1e-4",
    "FLUID": "fix         ff all fluid/force rho 1.2 mu 1.8e-5 field uniform 0.1 0 0",
    "COMPUTE": "compute     agg all agglomerate",
    "OUT": "fix         out all jkrflow/hdf5 out.h5 stats agg 1",
    "SET_EXTRA": "",
}

# The particles, as a data file (atom_style sphere: ID type diameter density x y z; velocities:
# ID vx vy vz wx wy wz). DATA cases replace one of its lines.
DATA = """jkrflow bad-input scene

2 atoms
1 atom types

0 1e-4 xlo xhi
0 1e-4 ylo yhi
0 1e-4 zlo zhi

Atoms # sphere

1 1 1e-5 2500 3e-5 5e-5 5e-5
2 1 1e-5 2500 7e-5 5e-5 5e-5

Velocities

1 0 0 0 0 0 0
2 0 0 0 0 0 0
"""

# An infinity for set (an atom-style variable; LAMMPS's readers refuse the word inf).
INF = "variable inf atom 1e308*10\n"

# (id, which line, its replacement, the message, error or warning)
CASES = [
    # pair_style / pair_coeff jkr/rolling
    ("pair-keyword-no-value", "PAIR_STYLE", "pair_style jkr/rolling min_steps", "keyword min_steps has no value", "error"),
    ("pair-reduction-range", "PAIR_STYLE", "pair_style jkr/rolling stiffness_reduction 2", "stiffness_reduction = 2 must be in (0, 1]", "error"),
    ("pair-impact-velocity", "PAIR_STYLE", "pair_style jkr/rolling impact_velocity -1", "impact_velocity = -1 must be > 0", "error"),
    ("pair-min-steps", "PAIR_STYLE", "pair_style jkr/rolling min_steps 0", "min_steps = 0 must be >= 1", "error"),
    ("pair-unknown-keyword", "PAIR_STYLE", "pair_style jkr/rolling dampening 2", "unknown keyword dampening", "error"),
    ("pair-normal-law", "PAIR_STYLE", "pair_style jkr/rolling normal dtm", "normal dtm is not one of jkr, hertz or dmt",
     "error"),
    ("pair-hertz-gamma", "PAIR_STYLE", "pair_style jkr/rolling normal hertz",
     "normal hertz has no adhesion: gamma = 0.01 of types 1 1 is not used", "warning"),
    ("pair-dmt-hysteresis", "PAIR_STYLE", "pair_style jkr/rolling normal dmt",
     "normal dmt has no rolling resistance: hysteresis = 0.5 of types 1 1 is not used", "warning"),
    ("wall-hertz-gamma", "PAIR_STYLE", "pair_style jkr/rolling normal hertz",
     "fix wall/jkr wall: the pair style's normal hertz has no adhesion: gamma = 0.01 is not used", "warning"),
    ("coeff-unknown-keyword", "PAIR_COEFF", "pair_coeff * * E 1e8 nu 0.3 e 0.5 mu 0.3 gamma 0.01 hysteresis 0.5 G 3e7",
     "pair_coeff jkr/rolling: unknown keyword G", "error"),
    ("coeff-poisson", "PAIR_COEFF", "pair_coeff * * E 1e8 nu 0.7 e 0.5 mu 0.3 gamma 0.01 hysteresis 0.5",
     "Poisson ratio nu = 0.7 must be in (-1, 0.5]", "error"),
    ("coeff-restitution", "PAIR_COEFF", "pair_coeff * * E 1e8 nu 0.3 e 0 mu 0.3 gamma 0.01 hysteresis 0.5",
     "restitution e = 0 must be in (0, 1]", "error"),
    ("coeff-friction", "PAIR_COEFF", "pair_coeff * * E 1e8 nu 0.3 e 0.5 mu -0.3 gamma 0.01 hysteresis 0.5",
     "friction mu = -0.3 must be >= 0", "error"),
    ("coeff-surface-energy", "PAIR_COEFF", "pair_coeff * * E 1e8 nu 0.3 e 0.5 mu 0.3 gamma -0.01 hysteresis 0.5",
     "surface energy gamma = -0.01 must be >= 0", "error"),
    ("coeff-hysteresis", "PAIR_COEFF", "pair_coeff * * E 1e8 nu 0.3 e 0.5 mu 0.3 gamma 0.01 hysteresis -1",
     "hysteresis = -1 must be >= 0", "error"),
    ("coeff-missing-gamma", "PAIR_COEFF", "pair_coeff * * E 1e8 nu 0.3 e 0.5 mu 0.3 hysteresis 0.5",
     "missing surface energy", "error"),
    ("pair-no-coeff", "PAIR_COEFF", "", "All pair coeffs are not set", "error"),   # LAMMPS's own check
    # the particles themselves (a data file's or set's values)
    # (LAMMPS's reader refuses the words nan and inf itself, with error->one, whose message is
    # lost when the screen is a pipe; a number that overflows, 1e400, reads as an infinity in
    # LAMMPS 2021 and is refused by LAMMPS 2025. An atom-style variable brings an infinity to the
    # styles with every LAMMPS: inf = 1e308*10.)
    ("data-infinite-diameter", "SET_EXTRA", INF + "set atom 2 diameter v_inf",
     "pair jkr/rolling: atom 2 has a radius that is not finite and > 0", "error"),
    ("data-negative-diameter", "DATA", ("1 1 1e-5 2500", "1 1 -1e-5 2500"),
     "pair jkr/rolling: atom 1 has a radius that is not finite and > 0", "error"),
    ("data-infinite-density", "SET_EXTRA", INF + "set atom 2 mass v_inf",
     "pair jkr/rolling: atom 2 has a mass that is not finite and > 0", "error"),
    ("data-infinite-velocity", "SET_EXTRA", INF + "set atom 2 vx v_inf",
     "pair jkr/rolling: atom 2 has a velocity that is not finite", "error"),
    ("data-infinite-spin", "SET_EXTRA", INF + "set atom 1 omega v_inf 0 0",
     "pair jkr/rolling: atom 1 has a spin (omega) that is not finite", "error"),
    ("atoms-overlap-deeply", "SET_EXTRA", "set atom 2 x 3.3e-5",
     "pair jkr/rolling: atoms 1 and 2 start overlapping by 1.4 of the smaller radius", "error"),
    ("atoms-overlap-warning", "SET_EXTRA", "set atom 2 x 3.9e-5", "contacts start deeper than the equilibrium overlap", "warning"),
    # fix wall/jkr
    ("wall-no-wall", "WALL", "fix wall all wall/jkr E 1e8 nu 0.3 e 0.5 mu 0.3 gamma 0.01 hysteresis 0.5",
     "no wall given (xplane, yplane, zplane or cylinder)", "error"),
    ("wall-two-walls", "WALL", "fix wall all wall/jkr E 1e8 nu 0.3 e 0.5 mu 0.3 gamma 0.01 hysteresis 0.5 zplane 0 NULL yplane 0 NULL",
     "one wall style per fix", "error"),
    ("wall-lo-above-hi", "WALL", "fix wall all wall/jkr E 1e8 nu 0.3 e 0.5 mu 0.3 gamma 0.01 hysteresis 0.5 zplane 1e-4 0",
     "zplane lo = 0.0001 must be below hi = 0", "error"),
    ("wall-cylinder-radius", "WALL", "fix wall all wall/jkr E 1e8 nu 0.3 e 0.5 mu 0.3 gamma 0.01 hysteresis 0.5 cylinder z 5e-5 5e-5 -1",
     "cylinder radius = -1 must be > 0", "error"),
    ("wall-missing-modulus", "WALL", "fix wall all wall/jkr nu 0.3 e 0.5 mu 0.3 gamma 0.01 hysteresis 0.5 zplane 0 NULL",
     "fix wall/jkr: missing wall Young's modulus 'E'", "error"),
    ("wall-empty-group", "WALL", "group none empty\nfix wall none wall/jkr E 1e8 nu 0.3 e 0.5 mu 0.3 gamma 0.01 hysteresis 0.5 zplane 0 NULL",
     "fix wall/jkr: group none holds no atoms", "warning"),
    ("wall-deep-start", "SET_EXTRA", "set atom 1 z 4.9e-6", "atoms start deeper in the wall than the equilibrium overlap", "warning"),
    # fix fluid/force
    ("fluid-yes-no", "FLUID", "fix ff all fluid/force rho 1.2 mu 1.8e-5 field uniform 0.1 0 0 torque maybe",
     "torque must be yes or no, not maybe", "error"),
    ("fluid-needs-values", "FLUID", "fix ff all fluid/force rho 1.2 mu 1.8e-5 field uniform 0.1 0", "needs 3 value(s)", "error"),
    ("fluid-alpha-range", "FLUID", "fix ff all fluid/force rho 1.2 mu 1.8e-5 field uniform 0.1 0 0 alpha 1.5",
     "fluid volume fraction alpha = 1.5 must be in (0, 1]", "error"),
    ("fluid-dt-fraction", "FLUID", "fix ff all fluid/force rho 1.2 mu 1.8e-5 field uniform 0.1 0 0 dt_fraction 0",
     "dt_fraction = 0 must be > 0", "error"),
    ("fluid-pipe-radius", "FLUID", "fix ff all fluid/force rho 1.2 mu 1.8e-5 field poiseuille 1 0 0 0",
     "pipe radius R = 0 must be > 0", "error"),
    ("fluid-unknown-field", "FLUID", "fix ff all fluid/force rho 1.2 mu 1.8e-5 field vortex 1",
     "unknown field vortex", "error"),
    ("fluid-unknown-keyword", "FLUID", "fix ff all fluid/force rho 1.2 mu 1.8e-5 field uniform 0.1 0 0 lift yes",
     "unknown keyword lift", "error"),
    ("fluid-missing-rho-mu", "FLUID", "fix ff all fluid/force field uniform 0.1 0 0",
     "missing fluid density 'rho' and viscosity 'mu'", "error"),
    ("fluid-density", "FLUID", "fix ff all fluid/force rho 0 mu 1.8e-5 field uniform 0.1 0 0",
     "fluid density rho = 0 must be > 0", "error"),
    ("fluid-missing-field", "FLUID", "fix ff all fluid/force rho 1.2 mu 1.8e-5", "missing 'field'", "error"),
    ("fluid-no-source-fix", "FLUID", "fix ff all fluid/force rho 1.2 mu 1.8e-5 field fix nosuch",
     "fluid-sample fix nosuch does not exist", "error"),
    ("fluid-source-columns", "FLUID", "fix src all store/state 0 vx vy\nfix ff all fluid/force rho 1.2 mu 1.8e-5 field fix src",
     "fix src must have a per-atom array of at least 7 columns", "error"),
    ("fluid-empty-group", "FLUID", "group none empty\nfix ff none fluid/force rho 1.2 mu 1.8e-5 field uniform 0.1 0 0",
     "fix fluid/force: group none holds no atoms", "warning"),
    # compute agglomerate
    ("agg-radial-axis", "COMPUTE", "compute agg all agglomerate radial w 0 0 1e-4 10", "radial axis must be x, y or z, not 'w'", "error"),
    ("agg-radial-radius", "COMPUTE", "compute agg all agglomerate radial x 0 0 0 10", "radial radius R = 0 must be > 0", "error"),
    ("agg-radial-sections", "COMPUTE", "compute agg all agglomerate radial x 0 0 1e-4 0", "radial sections = 0 must be >= 1", "error"),
    ("agg-norm", "COMPUTE", "compute agg all agglomerate radial x 0 0 1e-4 10 norm area", "norm must be 'sections' or 'volume', not 'area'", "error"),
    ("agg-histogram", "COMPUTE", "compute agg all agglomerate histogram 1", "histogram size = 1 must be >= 2", "error"),
    ("agg-unknown-keyword", "COMPUTE", "compute agg all agglomerate cutoff 2", "unknown keyword 'cutoff'", "error"),
    ("agg-wall-not-a-wall", "COMPUTE", "compute agg all agglomerate wall ff", "fix 'ff' is a fluid/force, not a wall/jkr (wall keyword)", "error"),
    ("agg-empty-group", "COMPUTE", "group none empty\ncompute agg none agglomerate", "compute agglomerate: group none holds no atoms", "warning"),
    # fix cfd/couple's solver arguments (checked when the fix is defined: no solver starts)
    ("couple-template-placeholder", "SET_EXTRA",
     'fix cpl all cfd/couple every 10 solver lesDemFoam case cfd force ff arg_template "-case {cas} -coupled"',
     "arg_template '-case {cas} -coupled': unknown placeholder {cas} (expected {case}, {parallel} or {nprocs})",
     "error"),
    ("couple-template-brace", "SET_EXTRA",
     'fix cpl all cfd/couple every 10 solver lesDemFoam force ff arg_template "-case {case -coupled"',
     "a { without its } in '{case'", "error"),
    ("couple-template-group", "SET_EXTRA",
     'fix cpl all cfd/couple every 10 solver lesDemFoam force ff arg_template "[-case {case} -coupled"',
     "a [ without its ]", "error"),
    ("couple-template-close", "SET_EXTRA",
     'fix cpl all cfd/couple every 10 solver lesDemFoam force ff arg_template "-case {case}] -coupled"',
     "a ] without its [", "error"),
    ("couple-template-closing-brace", "SET_EXTRA",
     'fix cpl all cfd/couple every 10 solver lesDemFoam force ff arg_template "-case case} -coupled"',
     "a } without its { in 'case}'", "error"),
    ("couple-template-nested", "SET_EXTRA",
     'fix cpl all cfd/couple every 10 solver lesDemFoam force ff arg_template "[-case [{case}] ] -coupled"',
     "a [ inside a [ ... ] group", "error"),
    ("couple-template-empty", "SET_EXTRA",
     'fix cpl all cfd/couple every 10 solver lesDemFoam force ff arg_template ""',
     "arg_template is empty (arg_template none appends no arguments)", "error"),
    # fix jkrflow/hdf5
    ("hdf5-no-file", "OUT", "fix out all jkrflow/hdf5", "expected a file name", "error"),
    ("hdf5-snapshot-interval", "OUT", "fix out all jkrflow/hdf5 out.h5 snapshot 0", "snapshot interval = 0 must be > 0", "error"),
    ("hdf5-xdmf", "OUT", "fix out all jkrflow/hdf5 out.h5 snapshot 1 xdmf maybe", "xdmf must be yes or no, not 'maybe'", "error"),
    ("hdf5-stats-not-agglomerate", "OUT", "compute ke1 all ke/atom\nfix out all jkrflow/hdf5 out.h5 stats ke1 1",
     "compute 'ke1' is a ke/atom, not an agglomerate (stats keyword)", "error"),
]


def input_for(line, replacement, d):
    text = BASE
    for key, value in LINES.items():
        text = text.replace(key, replacement if key == line else value)
    data = DATA
    if line == "DATA":
        old, new = replacement
        assert data.count(old + " ") + data.count(old + "\n") == 1, old
        data = data.replace(old, new, 1)
    d.mkdir(parents=True, exist_ok=True)
    (d / "atoms.data").write_text(data)
    return text


@pytest.mark.parametrize("case,line,replacement,message,kind", CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_named(tmp_path, case, line, replacement, message, kind):
    text = input_for(line, replacement, tmp_path)
    if kind == "error":
        with pytest.raises(RuntimeError) as err:
            lammps.run(text, tmp_path, {})
        assert message in str(err.value)
    else:
        out = lammps.run(text, tmp_path, {})
        assert "WARNING: " in out and message in out


def test_the_base_input_runs_cleanly(tmp_path):
    # The cases' common input, unchanged: no error and no warning of the plugin's styles, so each
    # case's message is its own.
    out = lammps.run(input_for(None, "", tmp_path), tmp_path, {})
    assert "WARNING" not in out.replace("WARNING: Using 'neigh_modify every 1 delay 0 check yes' setting during minimization", "")


def test_a_bad_atom_on_another_rank_is_named(tmp_path):
    # Two ranks, the box cut in x: atom 2 (on rank 1) gets an infinite velocity (an atom-style
    # variable: every LAMMPS takes it); every rank takes part in the check and the error names
    # atom 2 (its rank's lowest bad ID).
    text = input_for("SET_EXTRA", "variable vinf atom 1e308*10\nset atom 2 vx v_vinf", tmp_path)
    with pytest.raises(RuntimeError) as err:
        lammps.run(text.replace("read_data   atoms.data", "processors  2 1 1\nread_data   atoms.data"), tmp_path, {},
                   nprocs=2)
    assert "pair jkr/rolling: atom 2 has a velocity that is not finite" in str(err.value)
