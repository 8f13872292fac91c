"""LAMMPS-level physics of the plugin: head-on collisions (examples/collision/collision.in) in the
built lmp with jkrflow.so, against JKR theory (jkrflow.theory)."""
import pytest

from jkrflow import collision, theory

_, _, _, V_S = collision.material_scales(**collision.DEFAULTS)


def test_sticking_velocity_of_the_reference_pair():
    # Two 10 um spheres, E* = 1e8 Pa, gamma = 0.01, rho = 2500: v_s = 0.07092 m/s.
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
    assert e == pytest.approx(theory.undamped_restitution(ratio * V_S, V_S), rel=0.01, abs=0)


@pytest.mark.parametrize("e_in", [0.3, 0.7, 0.95])
def test_hertz_path_restitution_equals_input_within_1_percent(tmp_path, e_in):
    # gamma = 0 takes the Hertz path; the damping law (S_n = 2Ea, beta from e) must return e.
    e, stuck = collision.collide(0.1, tmp_path, gamma=0.0, e=e_in)
    assert not stuck
    assert e == pytest.approx(e_in, rel=0.01, abs=0)


@pytest.mark.parametrize("ratio", [0.9, 1.1, 2.0])
def test_reduced_stiffness_keeps_restitution_and_outcome(tmp_path, ratio):
    # E -> 1e-3 E with gamma scaled by the stiffness_reduction keyword (gamma (E_mod/E)^(2/5), paper
    # eqs. 23-24): the outcome at 0.9 and 1.1 v_s is unchanged and e(v0) agrees within 1 % with the
    # real-stiffness run. The collision is 1e-3^(-2/5) = 15.8x longer: time step and run scale with it.
    stretch = 1e-3 ** -0.4
    real = collision.run_collision(ratio * V_S, tmp_path / "real")
    soft = collision.run_collision(ratio * V_S, tmp_path / "soft", reduce=1e-3, dt=1e-9 * stretch,
                                   tend=6e-6 * stretch)
    assert soft["stuck"] == real["stuck"] == (ratio < 1.0)
    if ratio > 1.0:
        assert soft["e"] == pytest.approx(real["e"], rel=0.01, abs=0)
    assert "stiffness reduction 0.001" in soft["output"]


def test_oblique_impact_without_friction_applies_no_torque(tmp_path):
    # gamma = 0, mu = 0: the force is central, so no spin appears (exactly 0) and the orbital
    # angular momentum is conserved (velocity Verlet conserves it for central forces: 1e-9 relative,
    # round-off); the normal relative velocity is reversed with e = 0.7.
    r = collision.run_collision(0.1, tmp_path, vt=0.05, gamma=0.0, mu=0.0, e=0.7)
    assert not r["stuck"]
    assert r["spin"] == 0.0
    assert r["L"] == pytest.approx(r["L0"], rel=1e-9, abs=0)
    assert r["vt"] == pytest.approx(0.05, rel=0.02, abs=0)   # tangential: changed only by the turn of the normal


@pytest.mark.parametrize("gamma", [0.0, 0.01])
def test_oblique_impact_with_friction_conserves_total_angular_momentum(tmp_path, gamma):
    # mu = 0.3: friction takes tangential momentum and spins the spheres up; the torques match the
    # tangential forces (lever arms that add up to the distance of the centres) and the rolling
    # torques are equal and opposite, so orbital + spin angular momentum is conserved; velocity
    # Verlet keeps it to round-off (1e-9 relative).
    r = collision.run_collision(0.1, tmp_path, vt=0.05, gamma=gamma, mu=0.3, e=0.7)
    assert r["vt"] < 0.05 * 0.99
    assert abs(r["spin"]) > 1e-3 * abs(r["L0"])
    assert r["L"] == pytest.approx(r["L0"], rel=1e-9, abs=0)


def test_too_large_time_step_is_warned_about(tmp_path):
    # The reference pair's Hertz collision time at 2x its fastest speed is ~0.5 us; 2e-8 s resolves
    # it with ~25 steps, fewer than the default min_steps = 50: a warning naming the remedy.
    r = collision.run_collision(0.5 * V_S, tmp_path / "coarse", dt=2e-8)
    assert "WARNING: pair jkr/rolling: time step 2e-08 resolves the shortest collision" in r["output"]
    fine = collision.run_collision(0.5 * V_S, tmp_path / "fine", dt=1e-9)
    assert "resolves the shortest collision" not in fine["output"]


# --- damping convention (pair_style jkr/rolling damping hertz|contact) -----------------------------

@pytest.mark.parametrize("damping, expected", [("hertz", 0.406), ("contact", 0.676)])
def test_damped_sticking_velocity_matches_an_independent_integration(tmp_path, damping, expected):
    # e = 0.3, E* = 1e8 Pa, gamma = 0.01 J/m^2, d = 10 um, rho = 2500: the reference v_s is an
    # independent integration of the paper's eqs. 10-16 (jkrflow.theory.damped_collision: scipy's
    # RK45 on the relative coordinate, not the plugin's law; 0.406 m/s with eq. 16, 0.676 m/s with
    # S_n = 2Ea; undamped 0.0709). LAMMPS must stick at 0.99 v_s and rebound at 1.01 v_s: its v_s
    # lies within 1 %.
    R, E, meff, _ = collision.material_scales(**collision.DEFAULTS)
    v_ref = theory.damped_sticking_velocity(R, E, collision.DEFAULTS["gamma"], meff, 0.3, damping)
    assert v_ref == pytest.approx(expected, rel=0.005, abs=0)
    kw = dict(e=0.3, damping=damping, tend=2e-5)
    assert collision.run_collision(0.99 * v_ref, tmp_path / "below", **kw)["stuck"]
    assert not collision.run_collision(1.01 * v_ref, tmp_path / "above", **kw)["stuck"]


@pytest.mark.parametrize("damping", ["hertz", "contact"])
def test_damping_option_leaves_undamped_and_hertz_collisions_unchanged(tmp_path, damping):
    # e = 1 (no damping): e(v0) is JKR theory's whatever the option (1 %); gamma = 0: the two
    # damping sizes are the same (a = sqrt(R delta)), so e_measured = e_input within 1 %.
    e, stuck = collision.collide(1.1 * V_S, tmp_path / "undamped", damping=damping)
    assert not stuck
    assert e == pytest.approx(theory.undamped_restitution(1.1 * V_S, V_S), rel=0.01, abs=0)
    e, stuck = collision.collide(0.1, tmp_path / "hertz", gamma=0.0, e=0.3, damping=damping)
    assert not stuck
    assert e == pytest.approx(0.3, rel=0.01, abs=0)


def test_bad_damping_keyword_is_a_named_error(tmp_path):
    with pytest.raises(Exception) as err:
        collision.run_collision(0.1, tmp_path, damping="viscous")
    assert "damping viscous is not one of hertz" in str(err.value)
