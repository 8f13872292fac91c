// Lift (Loth & Dorgan 2009) and fluid torque (Dennis et al. 1980) on a sphere (DESIGN-physics.md
// §6): pure functions of plain numbers and 3-vectors. w = u_f - v_p is the slip, omega_f the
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
inline double J_star(double eps)
{
  if (eps < 0.1) return eps > 0.0 ? -140.0 * std::pow(eps, 5) * std::log(1.0 / (eps * eps)) : 0.0;
  if (eps > 20.0) return 1.0 - 0.287 / (eps * eps);
  return 0.3 * (1.0 + std::tanh(2.5 * (std::log10(eps) + 0.191))) * (2.0 / 3.0 + std::tanh(6.0 * eps - 1.92));
}

/// Shear-lift force on a sphere of diameter d in slip w and vorticity omega_f (fluid rho, nu):
/// F = (pi/8) rho d^2 |w|^2 C_L along w x omega_f, C_L = J*(eps) (12.92/pi) eps, eps = sqrt(nu |omega_f|)/|w|
/// (= sqrt(omega*/Re_p)). Written as F = (pi/8) rho d^2 |w| C_L (w x omega_f)/|omega_f|, which is the same
/// for w normal to omega_f and vanishes when they are parallel. Re_p is capped at Re_max.
inline void shear(const double *w, const double *omega_f, double d, double rho, double nu, double *F)
{
  F[0] = F[1] = F[2] = 0.0;
  const double w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  const double o2 = omega_f[0] * omega_f[0] + omega_f[1] * omega_f[1] + omega_f[2] * omega_f[2];
  if (!(w2 > 0.0) || !(o2 > 0.0)) return;
  const double wm = std::sqrt(w2), om = std::sqrt(o2);
  const double Re = d * wm / nu, Re_eff = Re < Re_max ? Re : Re_max;
  // eps = sqrt(omega*/Re_p) with omega* = |omega_f| d/|w|, at the capped Re_p.
  const double eps = std::sqrt(om * d / (wm * Re_eff));
  const double CL = J_star(eps) * (12.92 / pi) * eps;
  const double c = pi / 8.0 * rho * d * d * wm * CL / om;
  F[0] = c * (w[1] * omega_f[2] - w[2] * omega_f[1]);
  F[1] = c * (w[2] * omega_f[0] - w[0] * omega_f[2]);
  F[2] = c * (w[0] * omega_f[1] - w[1] * omega_f[0]);
}

/// Rotational lift: F = (pi/8) rho d^2 |w|^2 C_L along Omega x w, Omega = omega_f/2 - omega_p,
/// C_L = Omega* (1 - {0.675 + 0.15(1 + tanh[0.28(Omega* - 2)])} tanh[0.18 Re_p^(1/2)]),
/// Omega* = d|Omega|/|w|. Written as F = (pi/8) rho d^3 g (Omega x w) with g = C_L/Omega*: at low
/// Re_p, g -> 1 and F = pi r^3 rho (Omega x w) (Rubinow & Keller). Re_p is capped at Re_max.
inline void rotation(const double *w, const double *Omega, double d, double rho, double nu, double *F)
{
  F[0] = F[1] = F[2] = 0.0;
  const double w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  const double o2 = Omega[0] * Omega[0] + Omega[1] * Omega[1] + Omega[2] * Omega[2];
  if (!(w2 > 0.0) || !(o2 > 0.0)) return;
  const double wm = std::sqrt(w2), Re = d * wm / nu, Re_eff = Re < Re_max ? Re : Re_max;
  const double Os = d * std::sqrt(o2) / wm;
  const double g = 1.0 - (0.675 + 0.15 * (1.0 + std::tanh(0.28 * (Os - 2.0)))) * std::tanh(0.18 * std::sqrt(Re_eff));
  const double c = pi / 8.0 * rho * d * d * d * g;
  F[0] = c * (Omega[1] * w[2] - Omega[2] * w[1]);
  F[1] = c * (Omega[2] * w[0] - Omega[0] * w[2]);
  F[2] = c * (Omega[0] * w[1] - Omega[1] * w[0]);
}

/// Dennis et al. correction of the rotational (Stokes) torque: 1 for Re_r <= 32, else
/// (12.9/sqrt(Re_r) + 128.4/Re_r) Re_r/(64 pi); Re_r = d^2 |Omega|/nu.
inline double torque_factor(double Re_r)
{
  if (Re_r <= 32.0) return 1.0;
  return (12.9 / std::sqrt(Re_r) + 128.4 / Re_r) * Re_r / (64.0 * pi);
}

/// Fluid torque T = 8 pi mu r^3 Omega f(Re_r), Omega = omega_f/2 - omega_p.
inline void torque(const double *Omega, double d, double mu, double nu, double *T)
{
  const double r = 0.5 * d;
  const double o = std::sqrt(Omega[0] * Omega[0] + Omega[1] * Omega[1] + Omega[2] * Omega[2]);
  const double c = 8.0 * pi * mu * r * r * r * torque_factor(d * d * o / nu);
  T[0] = c * Omega[0];
  T[1] = c * Omega[1];
  T[2] = c * Omega[2];
}

}  // namespace lift
}  // namespace jkrflow
