"""python/jkrflow/theory.py against published and closed-form values (Johnson, Kendall & Roberts 1971; Hærvig et al. 2017)."""
import math

import pytest

from jkrflow import theory


def test_jkr_scales_closed_forms():
    R, E, g = 2.5e-6, 1e8, 0.01
    Fc, a0, dc = theory.jkr_scales(R, E, g)
    assert Fc == pytest.approx(3 * math.pi * g * R, rel=1e-14, abs=0)
    # F(a0) = 0: 4 E a0^3/(3R) = 4 sqrt(pi g E) a0^1.5
    assert 4 * E * a0**3 / (3 * R) == pytest.approx(4 * math.sqrt(math.pi * g * E) * a0**1.5, rel=1e-12, abs=0)
    # delta(a0) = 1.2114 deltaC (4 digits, JKR theory)
    d_a0 = a0**2 / R - 2 * math.sqrt(math.pi * g * a0 / E)
    assert d_a0 / dc == pytest.approx(1.2114, abs=1e-4)


def test_sticking_velocity_reference_value():
    # Two 10 um spheres, E* = 1e8, gamma = 0.01, rho = 2500: v_s = 0.07092 m/s (JKR theory, W = 0.9355 Fc deltaC).
    m = theory.sphere_mass(1e-5, 2500.0)
    assert theory.sticking_velocity(2.5e-6, 1e8, 0.01, m / 2) == pytest.approx(0.07092, abs=1e-5)


def test_reduced_stiffness_keeps_sticking_velocity():
    # gamma_mod = gamma (E_mod/E)^(2/5) keeps W and v_s (Haervig et al. 2017).
    m = theory.sphere_mass(1e-5, 2500.0) / 2
    v1 = theory.sticking_velocity(2.5e-6, 1e8, 0.01, m)
    v2 = theory.sticking_velocity(2.5e-6, 1e6, 0.01 * (1e-2) ** 0.4, m)
    assert v2 == pytest.approx(v1, rel=1e-12, abs=0)


def test_undamped_restitution_limits():
    assert theory.undamped_restitution(0.5, 1.0) == 0.0
    assert theory.undamped_restitution(2.0, 1.0) == pytest.approx(math.sqrt(0.75), rel=1e-15, abs=0)


def test_hertz_collision_time_scaling():
    # t_c ~ E^(-2/5) (Hertz)
    t1 = theory.hertz_collision_time(2.5e-6, 1e8, 6.5e-13, 0.1)
    t2 = theory.hertz_collision_time(2.5e-6, 1e6, 6.5e-13, 0.1)
    assert t2 / t1 == pytest.approx(100 ** 0.4, rel=1e-12, abs=0)
