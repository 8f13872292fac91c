"""Krijt rolling resistance through pair_style jkr/rolling in LAMMPS (Krijt et al. 2014): two
spheres held in contact, one spun at a constant rate (no integrator moves them): the torque on it
grows as k_r xi, k_r = 4 Fc (a/a0)^1.5, xi = R w t, and stays at k_r xi_crit past
xi_crit = a0 (dgamma/gamma)/12; the partner gets the opposite torque."""
import math

import pytest

from jkrflow import lammps, theory

SPIN = lammps.preamble("-5e-5 5e-5 -5e-5 5e-5 -5e-5 5e-5") + """
create_atoms 1 single 0.0 0.0 0.0
create_atoms 1 single ${dist} 0.0 0.0
set         type 1 diameter 1.0e-5
set         type 1 density 2500
set         atom 1 omega 0.0 0.0 ${w}
pair_style  jkr/rolling
pair_coeff  * * E 2.0e8 nu 0.0 e 1.0 mu 0.0 gamma 0.01 hysteresis 0.5
neighbor    1.0e-6 bin
timestep    1.0e-9
compute     tq all property/atom tqz
variable    tqa atom c_tq
variable    t1 equal v_tqa[1]
variable    t2 equal v_tqa[2]
thermo_style custom step v_t1 v_t2
thermo_modify format float %.15g
thermo      10
run         3000
"""


def test_rolling_torque_is_kr_xi_up_to_xi_crit(tmp_path):
    R, E, gamma = 2.5e-6, 1e8, 0.01            # E* of two spheres with E = 2e8, nu = 0
    Fc, a0, dC = theory.jkr_scales(R, E, gamma)
    delta = dC                                 # held at delta = deltaC: a from delta(a) by bisection
    lo, hi = a0 * 6 ** (-2 / 3), 3 * a0
    for _ in range(200):
        a = 0.5 * (lo + hi)
        d = a * a / R - 2 * math.sqrt(math.pi * gamma * a / E)
        lo, hi = (a, hi) if d < delta else (lo, a)
    kr = 4 * Fc * (a / a0) ** 1.5
    xi_crit = a0 * 0.5 / 12
    w = 2000.0                                  # xi grows by R w dt = 5e-12 m per step
    out = lammps.run(SPIN, tmp_path, dict(dist=1e-5 - delta, w=w))
    rows = []
    for line in out.split("Loop time")[0].splitlines():
        p = line.split()
        if len(p) == 3 and p[0].isdigit():
            rows.append((int(p[0]), float(p[1]), float(p[2])))
    assert len(rows) > 30
    for step, t1, t2 in rows[1:]:
        # The setup's force computation (step 0) does not advance the history, as in LAMMPS's
        # granular styles: after step n the displacement is n R w dt.
        xi = min(step * 1e-9 * R * w, xi_crit)
        assert -t1 == pytest.approx(kr * xi, rel=1e-6, abs=0), step   # opposes the spin (1e-6: a by bisection)
        assert t2 == pytest.approx(-t1, rel=1e-12, abs=0)             # and acts on the partner the other way
    assert rows[-1][0] * 1e-9 * R * w > 1.2 * xi_crit               # the run goes past xi_crit
    assert -rows[-1][1] == pytest.approx(kr * xi_crit, rel=1e-9, abs=0)   # rolling: the torque stays at M_crit
