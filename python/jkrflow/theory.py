"""Analytic JKR values used as references (DESIGN-physics.md §1).

These are the theory the simulations are checked against, not the simulation's law: the law the
LAMMPS styles compute lives in lammps-plugin/models/jkr_contact.h.
"""
import math

# Separation work of a JKR contact from -deltaC to 0, in units of Fc*deltaC (DESIGN-physics.md §1).
SEPARATION_WORK = 0.93550


def effective_modulus(E_i, nu_i, E_j, nu_j):
    """1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j."""
    return 1.0 / ((1.0 - nu_i**2) / E_i + (1.0 - nu_j**2) / E_j)


def jkr_scales(R, E, gamma):
    """(Fc, a0, deltaC) of a JKR contact of effective radius R and modulus E."""
    Fc = 3.0 * math.pi * gamma * R
    a0 = (9.0 * math.pi * gamma * R**2 / E) ** (1.0 / 3.0)
    deltaC = a0**2 / (2.0 * 6.0 ** (1.0 / 3.0) * R)
    return Fc, a0, deltaC


def sticking_velocity(R, E, gamma, meff):
    """Impact velocity below which an undamped head-on collision sticks: v_s = sqrt(2W/m*)."""
    Fc, _, deltaC = jkr_scales(R, E, gamma)
    return math.sqrt(2.0 * SEPARATION_WORK * Fc * deltaC / meff)


def undamped_restitution(v0, v_s):
    """Restitution of an undamped JKR collision: sqrt(1 - v_s^2/v0^2) above v_s, 0 below."""
    return math.sqrt(1.0 - (v_s / v0) ** 2) if v0 > v_s else 0.0


def hertz_collision_time(R, E, meff, v0):
    """Duration of a Hertz collision: 2.868 (m*^2/(R E^2 v0))^(1/5)."""
    return 2.868 * (meff**2 / (R * E**2 * v0)) ** 0.2


def sphere_mass(d, rho):
    return rho * math.pi * d**3 / 6.0
