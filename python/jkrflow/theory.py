"""Analytic JKR values used as references (Johnson, Kendall & Roberts 1971; doc/pair_jkr_rolling.rst).

These are the theory the simulations are checked against, not the simulation's law: the law the
LAMMPS styles compute lives in lammps-plugin/models/jkr_contact.h.
"""
import math

# Separation work of a JKR contact from -deltaC to 0, in units of Fc*deltaC (the integral of the JKR force).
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


def damped_collision(R, E, gamma, meff, e, damping, v0):
    """A damped head-on JKR collision by direct integration of the paper's eqs. 10-16 (scipy's RK45
    on the relative coordinate; not the plugin's law): delta(a) = a^2/R - 2 sqrt(pi gamma a/E)
    solved for the stable root, F_ne = 4Ea^3/(3R) - 4 sqrt(pi gamma E) a^1.5, damping
    F_d = -2 sqrt(5/6) beta sqrt(S_n m*) v_n with S_n = 2E sqrt(R max(delta, 0)) ("hertz", eq. 16)
    or 2Ea ("contact"); the contact forms at delta = 0 and breaks at delta = -deltaC. Returns the
    restitution coefficient (0: stuck within 40 collision times)."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import brentq
    _, _, dC = jkr_scales(R, E, gamma)
    beta = math.log(e) / math.sqrt(math.log(e) ** 2 + math.pi ** 2)
    a_break = (math.pi * gamma * R * R / (4 * E)) ** (1.0 / 3.0)    # d delta/da = 0: delta = -deltaC

    def radius(delta):
        delta = max(delta, -dC)    # (RK stages may step just past the break)
        f = lambda a: a * a / R - 2.0 * math.sqrt(math.pi * gamma * a / E) - delta
        if f(a_break) >= 0:
            return a_break
        hi = a_break * 2
        while f(hi) < 0:
            hi *= 2
        return brentq(f, a_break, hi, xtol=1e-18, rtol=1e-14)

    def rhs(t, y):       # y = (delta, d delta/dt): d delta/dt > 0 approaching
        delta, w = y
        a = radius(delta)
        fne = 4 * E * a ** 3 / (3 * R) - 4 * math.sqrt(math.pi * gamma * E) * a ** 1.5
        size = math.sqrt(R * max(delta, 0.0)) if damping == "hertz" else a
        eta = -2 * math.sqrt(5.0 / 6.0) * beta * math.sqrt(2 * E * size * meff)
        return [w, (-fne - eta * w) / meff]

    def breaks(t, y):
        return y[0] + dC
    breaks.terminal = True
    tc = hertz_collision_time(R, E, meff, v0)
    sol = solve_ivp(rhs, (0.0, 40 * tc), [0.0, v0], events=breaks, rtol=1e-10, atol=[1e-9 * dC, 1e-9 * v0])
    if sol.status != 1:
        return 0.0
    return -sol.y_events[0][0][1] / v0


def damped_sticking_velocity(R, E, gamma, meff, e, damping, rtol=1e-4):
    """The impact velocity below which the damped collision of damped_collision sticks (bisection)."""
    lo, hi = sticking_velocity(R, E, gamma, meff), 100 * sticking_velocity(R, E, gamma, meff)
    while hi - lo > rtol * lo:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if damped_collision(R, E, gamma, meff, e, damping, mid) == 0.0 else (lo, mid)
    return 0.5 * (lo + hi)


def sphere_mass(d, rho):
    return rho * math.pi * d**3 / 6.0


# --- fluid forces (doc/fix_fluid_force.rst): an independent Python statement of the laws, used by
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
