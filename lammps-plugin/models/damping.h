// Viscoelastic damping of a contact (the paper's eqs. 14-19): pure functions.
#pragma once

#include <cmath>

namespace jkrflow {
namespace damping {

/// beta = ln(e)/sqrt(ln^2(e) + pi^2) for a restitution coefficient e in (0, 1]; beta = 0 at e = 1.
inline double beta(double e)
{
  const double le = std::log(e);
  return le / std::sqrt(le * le + 3.14159265358979323846 * 3.14159265358979323846);
}

/// Damping coefficient eta >= 0 such that F_d = -eta * v (v: relative velocity along the
/// direction, positive when separating): eta = -2 sqrt(5/6) beta sqrt(S m*), S the contact stiffness.
inline double coefficient(double beta, double stiffness, double meff)
{
  return -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(stiffness * meff);
}

/// Which contact size sets the damping stiffnesses S_n = 2E a_d and S_t = 8G a_d of eqs. 14 and 19.
///   hertz:   a_d = sqrt(R max(delta, 0)), the paper's eqs. 16-17 (Hertz contact radius of the
///            overlap; no damping while a JKR contact is in tension);
///   contact: a_d = a, the JKR contact radius (damps in tension too; larger a with adhesion, so
///            stronger damping: the sticking velocity of the doc page's pair is 0.676 m/s against
///            0.406 m/s with hertz at e = 0.3).
/// Both agree for Hertz contacts (gamma = 0), where a = sqrt(R delta).
enum class Size { hertz, contact };

/// The contact size a_d that sets the damping stiffness (see Size).
inline double damping_radius(Size size, double a, double R, double delta)
{
  return size == Size::contact ? a : (delta > 0.0 ? std::sqrt(R * delta) : 0.0);
}

}  // namespace damping
}  // namespace jkrflow
