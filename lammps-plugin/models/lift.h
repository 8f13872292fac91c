// Lift (Loth & Dorgan 2009) and fluid torque (Dennis et al. 1980) on a sphere
// (Hærvig et al. 2018, §2.2): pure functions of plain numbers and 3-vectors. w = u_f - v_p is the slip, omega_f the
// fluid vorticity at the particle, omega_p its spin. Every term goes to zero smoothly (no NaN) at
// zero slip, zero vorticity or zero relative spin.
#pragma once

#include <cmath>

namespace jkrflow {
namespace lift {

constexpr double pi = 3.14159265358979323846;

/// Re_p above which the lift fits are not validated: the coefficients are held at their value there.
constexpr double Re_max = 50.0;

/// McLaughlin/Mei factor J*(eps) of the shear lift relative to Saffman's (Loth & Dorgan eq. 18-19).
/// The middle branch, 0.3 {1 + tanh[2.5(log10 eps + 0.191)]} {2/3 + tanh[6 eps - 1.92]}, is evaluated
/// through 1 + tanh(y) = 2/(1 + e^(-2y)): e^(-5 (log10 eps + 0.191)) = e^(-0.955) eps^(-5/ln 10) (the
/// same numbers, two exp and a log instead of two tanh and a log10).
inline double J_star(double eps)
{
  if (eps < 0.1) return eps > 0.0 ? -140.0 * std::pow(eps, 5) * std::log(1.0 / (eps * eps)) : 0.0;
  if (eps > 20.0) return 1.0 - 0.287 / (eps * eps);
  constexpr double c = 0.38481214455297860;    // e^(-5 * 0.191) = e^(-0.955)
  constexpr double p = 2.1714724095162588;     // 5 / ln(10)
  const double a = 2.0 / (1.0 + c * std::exp(-p * std::log(eps)));       // 1 + tanh[2.5(log10 eps + 0.191)]
  const double b = 2.0 / 3.0 + 1.0 - 2.0 / (1.0 + std::exp(12.0 * eps - 3.84));   // 2/3 + tanh(6 eps - 1.92)
  return 0.3 * a * b;
}

/// eps = sqrt(omega*/Re_p), omega* = |omega_f| d/|w|, for |w| = wm, |omega_f| = om: sqrt(nu |omega_f|)/|w|,
/// with Re_p capped at Re_max.
inline double shear_eps(double wm, double om, double d, double nu)
{
  return d * wm / nu < Re_max ? std::sqrt(nu * om) / wm : std::sqrt(om * d / (wm * Re_max));
}

/// Shear-lift force on a sphere of diameter d in slip w and vorticity omega_f (fluid rho, nu):
/// F = (pi/8) rho d^2 |w|^2 C_L along w x omega_f, C_L = J*(eps) (12.92/pi) eps, eps = sqrt(nu |omega_f|)/|w|
/// (= sqrt(omega*/Re_p)). Written as F = c_s (w x omega_f), c_s = (pi/8) rho d^2 |w| C_L/|omega_f|, which is the
/// same for w normal to omega_f and vanishes when they are parallel. Re_p is capped at Re_max.
/// c_s depends on the magnitudes |w| = wm and |omega_f| = om only (a caller may keep it while they hold).
inline double shear_coefficient(double wm, double om, double d, double rho, double nu)
{
  if (!(wm > 0.0) || !(om > 0.0)) return 0.0;
  const double eps = shear_eps(wm, om, d, nu);
  const double CL = J_star(eps) * (12.92 / pi) * eps;
  return pi / 8.0 * rho * d * d * wm * CL / om;
}

inline void shear(const double *w, double wm, const double *omega_f, double om, double d, double rho, double nu,
                  double *F)
{
  const double c = shear_coefficient(wm, om, d, rho, nu);
  F[0] = c * (w[1] * omega_f[2] - w[2] * omega_f[1]);
  F[1] = c * (w[2] * omega_f[0] - w[0] * omega_f[2]);
  F[2] = c * (w[0] * omega_f[1] - w[1] * omega_f[0]);
}

inline double norm(const double *a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

inline void shear(const double *w, const double *omega_f, double d, double rho, double nu, double *F)
{
  shear(w, norm(w), omega_f, norm(omega_f), d, rho, nu, F);
}

/// Rotational lift: F = (pi/8) rho d^2 |w|^2 C_L along Omega x w, Omega = omega_f/2 - omega_p,
/// C_L = Omega* (1 - {0.675 + 0.15(1 + tanh[0.28(Omega* - 2)])} tanh[0.18 Re_p^(1/2)]),
/// Omega* = d|Omega|/|w|. Written as F = c_r (Omega x w), c_r = (pi/8) rho d^3 g, g = C_L/Omega*: at low
/// Re_p, g -> 1 and F = pi r^3 rho (Omega x w) (Rubinow & Keller). Re_p is capped at Re_max. The
/// tanh are evaluated as 1 - 2/(1 + e^(2y)) (one exp each; same numbers). c_r depends on |w| = wm
/// and |Omega| = Om only.
inline double rotation_coefficient(double wm, double Om, double d, double rho, double nu)
{
  if (!(wm > 0.0) || !(Om > 0.0)) return 0.0;
  const double Re = d * wm / nu, Re_eff = Re < Re_max ? Re : Re_max;
  const double Os = d * Om / wm;
  const double t1 = 1.0 - 2.0 / (1.0 + std::exp(0.56 * (Os - 2.0)));        // tanh[0.28(Omega* - 2)]
  const double t2 = 1.0 - 2.0 / (1.0 + std::exp(0.36 * std::sqrt(Re_eff)));  // tanh[0.18 Re^(1/2)]
  const double g = 1.0 - (0.675 + 0.15 * (1.0 + t1)) * t2;
  return pi / 8.0 * rho * d * d * d * g;
}

inline void rotation(const double *w, double wm, const double *Omega, double Om, double d, double rho, double nu,
                     double *F)
{
  const double c = rotation_coefficient(wm, Om, d, rho, nu);
  F[0] = c * (Omega[1] * w[2] - Omega[2] * w[1]);
  F[1] = c * (Omega[2] * w[0] - Omega[0] * w[2]);
  F[2] = c * (Omega[0] * w[1] - Omega[1] * w[0]);
}

inline void rotation(const double *w, const double *Omega, double d, double rho, double nu, double *F)
{
  rotation(w, norm(w), Omega, norm(Omega), d, rho, nu, F);
}

/// Dennis et al. correction of the rotational (Stokes) torque: 1 for Re_r <= 32, else
/// (12.9/sqrt(Re_r) + 128.4/Re_r) Re_r/(64 pi); Re_r = d^2 |Omega|/nu.
inline double torque_factor(double Re_r)
{
  if (Re_r <= 32.0) return 1.0;
  return (12.9 / std::sqrt(Re_r) + 128.4 / Re_r) * Re_r / (64.0 * pi);
}

/// Fluid torque T = c_t Omega, c_t = 8 pi mu r^3 f(Re_r), Omega = omega_f/2 - omega_p (|Omega| = Om).
inline double torque_coefficient(double Om, double d, double mu, double nu)
{
  const double r = 0.5 * d;
  return 8.0 * pi * mu * r * r * r * torque_factor(d * d * Om / nu);
}

inline void torque(const double *Omega, double Om, double d, double mu, double nu, double *T)
{
  const double c = torque_coefficient(Om, d, mu, nu);
  T[0] = c * Omega[0];
  T[1] = c * Omega[1];
  T[2] = c * Omega[2];
}

inline void torque(const double *Omega, double d, double mu, double nu, double *T)
{
  torque(Omega, norm(Omega), d, mu, nu, T);
}


/// Whether eps = sqrt(omega*/Re_p) is below 0.1, J*'s low branch, for |w|^2 = w2, |omega_f|^2 = om2
/// (Re_p capped at Re_max as in shear_coefficient): nu^2 |omega_f|^2 < 1e-4 |w|^4 below the cap,
/// |omega_f|^2 d^2 < 1e-4 Re_max^2 |w|^2 above it (no square root); 1 or 0.
inline double low_branch(double w2, double om2, double d, double nu)
{
  if (d * d * w2 < Re_max * Re_max * nu * nu) return nu * nu * om2 < 1e-4 * w2 * w2 ? 1.0 : 0.0;
  return om2 * d * d < 1e-4 * Re_max * Re_max * w2 ? 1.0 : 0.0;
}

/// Whether squares within tol of those at eps could put eps on the other side of 0.1: eps moves by
/// less than about 3 tol/4 relative (|w| and |omega_f| within tol/2), so a window of 2 tol is safe.
inline double near_jump(double eps, double tol) { return std::fabs(eps / 0.1 - 1.0) <= 2.0 * tol ? 1.0 : 0.0; }

/// The lift and torque coefficients of one particle (F = c_s (w x omega_f) + c_r (Omega x w),
/// T = c_t Omega) with the window in which they are kept: |w|^2, |omega_f|^2, |Omega|^2 each within
/// a relative tol of the values they were computed at, the same diameter and, when eps was near
/// 0.1 (where J* jumps by a factor of 3), the same J* branch. They depend on those only, which
/// change slowly between collisions (|w|^2 by about 2 dt/tau_p a step, |Omega|^2 by
/// 2 dt/tau_r = 6.7 dt/tau_p), so a particle may keep them while they stay close: the force
/// directions are always the current ones. The window is stored as bounds, so that the test a
/// particle makes every step is a few comparisons.
struct Coefficients {
  double d = -1.0;                            // the diameter (-1: never computed)
  double w2_lo = 0.0, w2_hi = -1.0, om2_lo = 0.0, om2_hi = -1.0, Om2_lo = 0.0, Om2_hi = -1.0;
  double low = -1.0;                          // J*'s low branch (eps < 0.1): 1 or 0
  double near_jump = 0.0;                     // 1: eps close enough to 0.1 to cross it within the window
  double shear = 0.0, rotation = 0.0, torque = 0.0;
};

/// Whether the kept coefficients c still serve |w|^2 = w2, |omega_f|^2 = om2, |Omega|^2 = Om2 and
/// diameter d (false for a NaN and for never-computed ones).
inline bool holds(const Coefficients &c, double w2, double om2, double Om2, double d, double nu)
{
  if (!(d == c.d && w2 >= c.w2_lo && w2 <= c.w2_hi && Om2 >= c.Om2_lo && Om2 <= c.Om2_hi && om2 >= c.om2_lo &&
        om2 <= c.om2_hi))
    return false;
  return c.near_jump == 0.0 || low_branch(w2, om2, d, nu) == c.low;
}

/// The bounds of x's window: within the relative tol of x, or everything when no kept coefficient
/// depends on x.
inline void window(bool used, double x, double tol, double &lo, double &hi)
{
  lo = used ? x - tol * x : -HUGE_VAL;
  hi = used ? x + tol * x : HUGE_VAL;
}

/// The coefficients for |w|^2 = w2, |omega_f|^2 = om2, |Omega|^2 = Om2, diameter d (fluid rho, mu,
/// nu), kept within the relative tolerance tol of the squares (tol = 0: only equal values, i.e. the
/// fits' numbers exactly). A term switched off gets 0, and what only it depends on does not narrow
/// the window (the torque alone does not depend on |w|).
inline Coefficients coefficients(double w2, double om2, double Om2, double d, double rho, double mu, double nu,
                                 double tol, bool shear_on, bool rotation_on, bool torque_on)
{
  Coefficients c;
  c.d = d;
  window(shear_on || rotation_on, w2, tol, c.w2_lo, c.w2_hi);
  window(shear_on, om2, tol, c.om2_lo, c.om2_hi);
  window(rotation_on || torque_on, Om2, tol, c.Om2_lo, c.Om2_hi);
  const double wm = std::sqrt(w2), Omm = std::sqrt(Om2);
  if (shear_on) {
    const double omm = std::sqrt(om2);
    c.low = low_branch(w2, om2, d, nu);
    c.near_jump = wm > 0.0 ? near_jump(shear_eps(wm, omm, d, nu), tol) : 0.0;
    c.shear = shear_coefficient(wm, omm, d, rho, nu);
  }
  if (rotation_on) c.rotation = rotation_coefficient(wm, Omm, d, rho, nu);
  if (torque_on) c.torque = torque_coefficient(Omm, d, mu, nu);
  return c;
}

}  // namespace lift
}  // namespace jkrflow
