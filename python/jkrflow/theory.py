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


# --- fluid forces (DESIGN-physics.md §5-6): an independent Python statement of the laws, used by
# the tests as the reference for the C++ ones in lammps-plugin/models/.

def response_time(d, rho_p, mu):
    """Stokes particle response time tau_p = rho_p d^2 / (18 mu)."""
    return rho_p * d * d / (18.0 * mu)


def spin_response_time(d, rho_p, mu):
    """Decay time of a sphere's spin in still fluid under the Stokes torque: rho_p d^2 / (60 mu)."""
    return rho_p * d * d / (60.0 * mu)


def bso_drag(phi, Re):
    """Benyahia-Syamlal-O'Brien (2006) drag factor F(phi, Re), Re = rho_f alpha |w| d / (2 mu)."""
    w = math.exp(-10.0 * (0.4 - phi) / phi) if phi > 0 else 0.0
    dense = 10.0 * phi / (1.0 - phi) ** 3
    sp = math.sqrt(phi / 2.0)
    lp = phi * math.log(phi) if phi > 0 else 0.0

    def mix(c1, c2, c3):
        return (1 - w) * (1 + 3 * sp + 135.0 / 64.0 * lp + c1 * phi) / (1 + 0.681 * phi - c2 * phi ** 2 + c3 * phi ** 3) + w * dense

    F0 = mix(17.14, 8.48, 8.16) if phi < 0.4 else dense
    F2 = mix(17.89, 11.03, 15.41) if phi < 0.4 else dense
    F3 = 0.9351 * phi + 0.03667 if phi < 0.0953 else 0.0673 + 0.212 * phi + 0.0232 / (1 - phi) ** 5
    if phi <= 0.01:
        ReT1 = (F2 - 1.0) / (3.0 / 8.0 - F3)
        return 1.0 + 3.0 * Re / 8.0 if Re <= ReT1 else F2 + F3 * Re
    F1 = math.sqrt(2.0 / phi) / 40.0 if phi <= 0.1 else 0.11 + 5.1e-4 * math.exp(11.6 * phi)
    ReT2 = (F3 + math.sqrt(F3 * F3 - 4 * F1 * (F0 - F2))) / (2 * F1)
    return F0 + F1 * Re * Re if Re <= ReT2 else F2 + F3 * Re


def terminal_velocity_bso(d, rho_p, rho_f, mu, g, alpha):
    """Settling velocity where 3 pi mu d alpha^2 F(Re) v = (rho_p - rho_f) g pi d^3/6, by bisection."""
    weight = (rho_p - rho_f) * g * math.pi * d ** 3 / 6.0
    lo, hi = 0.0, weight / (3 * math.pi * mu * d * alpha ** 2 * 0.5)
    for _ in range(200):
        v = 0.5 * (lo + hi)
        Re = rho_f * alpha * v * d / (2 * mu)
        if 3 * math.pi * mu * d * alpha ** 2 * bso_drag(1 - alpha, Re) * v > weight:
            hi = v
        else:
            lo = v
    return 0.5 * (lo + hi)
