"""jkrflow.pipe.dns: the El Khoury et al. (2013) pipe DNS files are read as their headers state,
the interpolation to Re_b = 10 000 is consistent with the bulk flow and with Blasius' friction
law, and the fidelity measures are zero for the reference itself and exact for a scaled copy."""
import math

import numpy as np
import pytest

from jkrflow import pipe


def bulk_plus(p):
    """U_b+ = 2 int_0^1 U+ r dr (r = 1 - y/R), from the profile alone."""
    r = 1 - p.y_plus / p.re_tau
    return -2 * np.trapz(p.U_plus * r, r)


@pytest.mark.parametrize("case,re_b,re_tau", [("180", 5300, 181.054), ("360", 11700, 361.218), ("550", 19000, 550.063)])
def test_files_are_read_as_their_headers_state(case, re_b, re_tau):
    p = pipe.dns.load(case)
    assert p.re_b == re_b and p.re_tau == pytest.approx(re_tau, abs=1e-3)
    assert p.y_plus[0] == pytest.approx(0, abs=1e-9) and p.y_plus[-1] == pytest.approx(p.re_tau, rel=1e-9)
    assert np.all(np.diff(p.y_plus) > 0)
    # the column read as U+ integrates to the bulk velocity the header's Re_b and Re_tau give:
    # U_b/u_tau = Re_b/(2 Re_tau) (El Khoury et al.'s normalisation, nu/u_tau and u_tau), within 1e-4
    assert bulk_plus(p) == pytest.approx(re_b / (2 * p.re_tau), rel=1e-4)
    # the wall: U+ = y+ in the sublayer (within 1 % at y+ < 1)
    near = (p.y_plus > 0.05) & (p.y_plus < 1)
    assert np.allclose(p.U_plus[near], p.y_plus[near], rtol=0.01)


def test_interpolation_reproduces_the_cases_and_is_consistent_between_them():
    for case in ("180", "360"):
        p = pipe.dns.load(case)
        q = pipe.dns.at_bulk_reynolds(p.re_b)
        assert q.re_tau == pytest.approx(p.re_tau, rel=1e-12)
        y = np.array([1.0, 10.0, 30.0, 100.0, 0.9 * p.re_tau])
        # (resampled on the 600-point grid of at_bulk_reynolds: linear interpolation, within 0.1 %)
        assert np.allclose(q.U(y), p.U(y), rtol=1e-3) and np.allclose(q.u_rms(y), p.u_rms(y), rtol=1e-3)
    ref = pipe.dns.at_bulk_reynolds(1e4)
    # Re_tau at Re_b = 10 000 against Blasius' law (lambda = 0.316 Re^-1/4): within 1 %
    assert ref.re_tau == pytest.approx(pipe.case.blasius_re_tau(1e4), rel=0.01)
    # the interpolated profile carries the bulk flow it should, U_b+ = Re_b/(2 Re_tau), within 0.5 %
    assert bulk_plus(ref) == pytest.approx(1e4 / (2 * ref.re_tau), rel=0.005)
    # and lies between the bracketing cases at fixed y+ in the inner region
    lo, hi = pipe.dns.load("180"), pipe.dns.load("360")
    y = np.array([5.0, 15.0, 50.0])
    u = ref.u_rms(y)
    assert np.all((u - lo.u_rms(y)) * (u - hi.u_rms(y)) <= 1e-12)


def test_interpolation_predicts_a_left_out_case():
    # Re_tau = 361 from the 180 and 550 files alone: the blend of inner and outer scaling holds it
    # within 0.5 % in Re_tau, 1.5 % in U+ over 5 < y+ < 0.8 Re_tau and 2 % in u_z,rms+ over
    # 1 < y+ < 0.8 Re_tau (pure inner scaling, y_k+ = y+, misses U_c+ by 2.4 % and u_rms+ by 24 %)
    true = pipe.dns.load("360")
    p = pipe.dns.at_bulk_reynolds(true.re_b, cases=("180", "550"))
    assert p.re_tau == pytest.approx(true.re_tau, rel=0.005)
    y = np.geomspace(5, 0.8 * true.re_tau, 80)
    assert np.max(np.abs(p.U(y) / true.U(y) - 1)) < 0.015
    y = np.geomspace(1, 0.8 * true.re_tau, 80)
    assert np.max(np.abs(p.u_rms(y) / true.u_rms(y) - 1)) < 0.02


def test_streamwise_rms_column_has_the_published_inner_peak():
    # the inner peak of u_z,rms+ in El Khoury et al.'s (2013) Re_tau = 180 profiles: 2.67 at y+ ~ 15
    # (the radial and azimuthal rms peak below 1.1, at y+ ~ 57 and 37: a wrong column fails); 1 %
    peak, y = pipe.dns.load("180").u_rms_peak()
    assert peak == pytest.approx(2.67, rel=0.01) and y == pytest.approx(15, abs=1)


def test_out_of_range_and_unknown_cases_are_named():
    with pytest.raises(ValueError, match="outside the DNS cases' range 5300 .. 19000"):
        pipe.dns.at_bulk_reynolds(4000)
    with pytest.raises(ValueError, match="no case '1000'"):
        pipe.dns.load("1000")


def test_peak_of_a_parabola_is_found_between_grid_points():
    y = np.linspace(0, 40, 41)
    u = 2.7 - 0.01 * (y - 14.6) ** 2
    p = pipe.dns.Profile(1e4, 40.0, y, y, u, "test")
    peak, at = p.u_rms_peak()
    assert peak == pytest.approx(2.7, rel=1e-12) and at == pytest.approx(14.6, rel=1e-12)


def test_fidelity_is_zero_for_the_reference_and_exact_for_a_scaled_copy():
    ref = pipe.dns.at_bulk_reynolds(1e4)
    y = np.geomspace(1, 0.95 * ref.re_tau, 60)
    same = pipe.dns.fidelity(y, ref.U(y), ref.re_tau, ref, ref.u_rms(y), ref.U_centre_over_U_bulk())
    assert same["re_tau_rel_error"] == 0 and same["U_centre_over_U_bulk_rel_error"] == 0
    assert same["U_plus_log_band_max_rel_error"] < 1e-12 and same["U_plus_max_rel_error"] < 1e-12
    assert abs(same["u_rms_plus_peak_rel_error"]) < 0.01    # the grid peak of a 60-point profile
    high = pipe.dns.fidelity(y, 1.1 * ref.U(y), 0.9 * ref.re_tau, ref, 0.8 * ref.u_rms(y))
    assert high["re_tau_rel_error"] == pytest.approx(-0.1, rel=1e-12)
    assert high["U_plus_log_band_max_rel_error"] == pytest.approx(0.1, rel=1e-9)
    assert high["U_plus_mean_rel_error"] == pytest.approx(0.1, rel=1e-9)
    assert high["u_rms_plus_peak_rel_error"] == pytest.approx(-0.2, abs=0.01)
    # the log band 30 < y+ < 0.3 Re_tau is taken in the LES's own wall units
    bump = ref.U(y) * np.where(y > 0.3 * 0.9 * ref.re_tau, 1.5, 1.0)
    assert pipe.dns.fidelity(y, bump, 0.9 * ref.re_tau, ref)["U_plus_log_band_max_rel_error"] < 1e-12
    none = pipe.dns.fidelity([1.0, 2.0], [1.0, 2.0], ref.re_tau, ref)
    assert math.isnan(none["U_plus_log_band_max_rel_error"])
