"""LAMMPS-level physics of the plugin: head-on collisions (examples/collision/collision.in) in the
built lmp with jkrflow.so, against JKR theory (DESIGN-physics.md §1)."""
import pytest

from jkrflow import collision, theory

_, _, _, V_S = collision.material_scales(**collision.DEFAULTS)


def test_sticking_velocity_of_the_reference_pair():
    # DESIGN-physics.md §1: two 10 um spheres, E* = 1e8 Pa, gamma = 0.01, rho = 2500: v_s = 0.07092 m/s.
    assert V_S == pytest.approx(0.07092, abs=1e-5)


@pytest.mark.parametrize("ratio", [0.5, 0.75, 0.9, 0.99])
def test_undamped_jkr_contact_sticks_below_v_s(tmp_path, ratio):
    # Stuck: at the end the pair is still inside the tension range (gap <= deltaC).
    e, stuck = collision.collide(ratio * V_S, tmp_path)
    assert stuck and e == 0.0


@pytest.mark.parametrize("ratio", [1.1, 2.0])
def test_undamped_jkr_rebound_matches_theory_within_1_percent(tmp_path, ratio):
    # e = sqrt(1 - v_s^2/v0^2): 0.4166 at 1.1, 0.8660 at 2.0; tolerance 1 % (the contact issue's).
    e, stuck = collision.collide(ratio * V_S, tmp_path)
    assert not stuck
    assert e == pytest.approx(theory.undamped_restitution(ratio * V_S, V_S), rel=0.01)


@pytest.mark.parametrize("e_in", [0.3, 0.7, 0.95])
def test_hertz_path_restitution_equals_input_within_1_percent(tmp_path, e_in):
    # gamma = 0 takes the Hertz path; the damping law (S_n = 2Ea, beta from e) must return e.
    e, stuck = collision.collide(0.1, tmp_path, gamma=0.0, e=e_in)
    assert not stuck
    assert e == pytest.approx(e_in, rel=0.01)
