"""The pipe's initial field (python/jkrflow/pipe/flow.py): the mean profile has the bulk velocity,
the perturbation is divergence-free, periodic along the pipe and zero at the wall."""
import numpy as np
import pytest

from jkrflow import pipe

R, L, U = 1e-3, 8e-3, 75.0


def test_mean_profile_has_the_bulk_velocity():
    # (2/R^2) int_0^R U(r) r dr = U for the 1/7 law with U_c = 60/49 U (midpoint rule, 1e-6).
    r = (np.arange(200000) + 0.5) * R / 200000
    bulk = 2 / R**2 * np.sum(pipe.flow.mean_profile(r, R, U) * r) * R / 200000
    assert bulk == pytest.approx(U, rel=1e-6)
    assert pipe.flow.mean_profile(np.array([R, 1.1 * R]), R, U).tolist() == [0.0, 0.0]


def test_perturbation_is_divergence_free_periodic_and_zero_at_the_wall():
    rng = np.random.default_rng(1)
    n = 2000
    rr = R * np.sqrt(rng.random(n)) * 0.95
    t = 2 * np.pi * rng.random(n)
    x = np.stack([L * rng.random(n), rr * np.cos(t), rr * np.sin(t)], axis=1)
    u = pipe.flow.perturbation(x, R, L, 15.0)
    assert np.sqrt(np.mean(np.sum(u**2, axis=1))) == pytest.approx(15.0, rel=1e-12)
    # div u by central differences (h = 1e-4 R; the truncation error is ~1e-8 of |u|/R)
    h = 1e-4 * R
    f = lambda y: pipe.flow.vortex_modes(y, R, L)   # noqa: E731
    div = np.zeros(n)
    for d in range(3):
        e = np.zeros(3)
        e[d] = h
        div += (f(x + e)[:, d] - f(x - e)[:, d]) / (2 * h)
    assert np.max(np.abs(div)) < 1e-6 * np.abs(f(x)).max() / R
    # periodic along x and zero on the wall
    wall = np.stack([L * rng.random(50), R * np.cos(t[:50]), R * np.sin(t[:50])], axis=1)
    v = f(np.vstack([x[:50], x[:50] + [L, 0, 0], wall]))
    np.testing.assert_allclose(v[:50], v[50:100], rtol=0, atol=1e-9 * np.abs(v[:50]).max())
    assert np.abs(v[100:]).max() < 1e-12 * np.abs(v[:50]).max()
