"""pair_style jkr/rolling normal dmt in LAMMPS (Derjaguin, Muller & Toporov 1975): the force is
Hertz's less the constant pull-off 4 pi gamma R while the spheres overlap, so (1) an undamped
head-on collision is elastic, e = 1, at any speed, and (2) a damped pair pressed together at rest
settles at the overlap where the two balance, delta_eq = (3 pi gamma sqrt(R)/E*)^(2/3)."""
import math

import pytest

from jkrflow import collision, lammps

D, RHO, E, GAMMA = 1.0e-5, 2500.0, 2.0e8, 0.01     # E* = E/2 = 1e8 Pa (nu = 0), R* = d/4
R, ESTAR = D / 4.0, E / 2.0
DELTA_EQ = (3.0 * math.pi * GAMMA * math.sqrt(R) / ESTAR) ** (2.0 / 3.0)   # 13.05 nm

PAIR = lammps.preamble("-2e-5 2e-5 -2e-5 2e-5 -2e-5 2e-5") + f"""
create_atoms 1 single 0.0 0.0 0.0
create_atoms 1 single ${{x2}} 0.0 0.0
set         type 1 diameter {D!r}
set         type 1 density {RHO!r}
pair_style  jkr/rolling normal dmt
pair_coeff  * * E {E!r} nu 0.0 e 0.3 mu 0.3 gamma {GAMMA!r} hysteresis 0.0
neighbor    1.0e-6 bin
fix         integrate all nve/sphere
timestep    1.0e-9
variable    overlap equal {D!r}-(x[2]-x[1])
variable    vrel equal vx[2]-vx[1]
run         50000
print "JKRFLOW_RESULT overlap ${{overlap}} vrel ${{vrel}}"
"""


@pytest.mark.parametrize("v0", [0.02, 0.2])
def test_undamped_dmt_collision_is_elastic_within_1_percent(tmp_path, v0):
    # e = 1 exactly for a conservative law; 1 % covers velocity Verlet's error at the force's jump
    # by the pull-off as the contact forms and breaks, below 2 Fpo dt/(m* v0) = 4.8e-3 at 0.02 m/s
    # with dt = 0.1 ns.
    e, stuck = collision.collide(v0, tmp_path, dt=1e-10, normal="dmt", gamma=GAMMA, e=1.0, E=E, nu=0.0, d=D,
                                 rho=RHO, hyst=0.0)
    assert not stuck
    assert e == pytest.approx(1.0, rel=0.01, abs=0)


def test_damped_dmt_pair_settles_at_the_equilibrium_overlap_within_1_percent(tmp_path):
    # Start at rest with half the equilibrium overlap; the damped oscillation (period
    # 2 pi sqrt(m*/k_eq) = 0.85 us, k_eq = 2 E* sqrt(R delta_eq)) dies out well within the 50 us run.
    out = lammps.run(PAIR, tmp_path, {"x2": D - 0.5 * DELTA_EQ})
    res = lammps.results(out)
    assert res["overlap"] == pytest.approx(DELTA_EQ, rel=0.01, abs=0)
    assert abs(res["vrel"]) < 1e-4
    assert "WARNING" not in out   # no deep-start warning: half the equilibrium overlap is not deep


def test_the_normal_law_cannot_change_within_a_simulation(tmp_path):
    # The contacts' histories hold the slots of the law that wrote them: a run, then another law.
    text = PAIR.replace("pair_style  jkr/rolling normal dmt", "pair_style  jkr/rolling").replace(
        "run         50000", "run         10\npair_style  jkr/rolling normal dmt")
    with pytest.raises(RuntimeError, match="the normal law cannot change from jkr to dmt within one simulation"):
        lammps.run(text, tmp_path, {"x2": D - 0.5 * DELTA_EQ})


def test_the_normal_law_is_kept_in_a_restart_file(tmp_path):
    # Written after 10 steps of a DMT pair, read back: the pair settles at DMT's equilibrium overlap
    # (JKR's, 1.2114 deltaC = 9.05 nm for this pair, is 31 % below DMT's 13.05 nm), and another law is
    # refused as within the same simulation.
    first = PAIR.replace("run         50000", "run         10\nwrite_restart ${dir}/dmt.restart")
    lammps.run(first, tmp_path / "write", {"x2": D - 0.5 * DELTA_EQ, "dir": str(tmp_path)})
    rest = PAIR[PAIR.index("variable    overlap"):]
    again = ("plugin load ${plugin}\nread_restart ${file}\nneighbor 1.0e-6 bin\nfix integrate all nve/sphere\n"
             "timestep 1.0e-9\n" + rest)
    res = lammps.results(lammps.run(again, tmp_path / "read", {"file": str(tmp_path / "dmt.restart")}))
    assert res["overlap"] == pytest.approx(DELTA_EQ, rel=0.01, abs=0)
    other = again.replace("fix integrate all nve/sphere\n", "pair_style jkr/rolling normal jkr\nfix integrate all nve/sphere\n")
    with pytest.raises(RuntimeError, match="the normal law cannot change from dmt to jkr within one simulation"):
        lammps.run(other, tmp_path / "other", {"file": str(tmp_path / "dmt.restart")})
