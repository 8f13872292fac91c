// Viscoelastic damping of a contact (DESIGN-physics.md §1, paper eqs. 14-16): pure functions.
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

}  // namespace damping
}  // namespace jkrflow
