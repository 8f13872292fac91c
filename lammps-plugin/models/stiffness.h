// Reduced stiffness and collision-time estimates (Hærvig et al. 2017).
#pragma once

#include <cmath>

namespace jkrflow {
namespace stiffness {

/// Surface energy that keeps the separation work W (and so the sticking velocity) when the
/// modulus is scaled by factor = E_mod/E: gamma_mod = gamma * factor^(2/5).
inline double reduced_surface_energy(double gamma, double factor) { return gamma * std::pow(factor, 0.4); }

/// Hertz collision time t_c = 2.868 (m*^2/(R E^2 v0))^(1/5) of an impact at speed v0.
inline double hertz_collision_time(double meff, double R, double E, double v0)
{
  return 2.868 * std::pow(meff * meff / (R * E * E * v0), 0.2);
}

}  // namespace stiffness
}  // namespace jkrflow
