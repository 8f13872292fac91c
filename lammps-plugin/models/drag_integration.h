// How the fluid relaxation of a particle is integrated over one DEM step: pure functions.
//
// Velocity Verlet computes the force at the half-step velocity and kicks with it for a whole step,
// so a linear drag F = k (u - v) relaxes the slip by a factor 1 - h per step, h = dt k/m = dt/tau:
// explicit Euler, unstable for h >= 2 and inaccurate well before. The exponential scheme solves
//   m dv/dt = k (u - v) + F_n
// exactly over the step with u, k and the rest F_n (lift, buoyancy, contacts, gravity) frozen:
//   v(t + dt) = v* + (v - v*) e^{-h},  v* = u + F_n/k,
// which is Verlet's kick of the total force scaled by phi(h) = (1 - e^{-h})/h (exponential Euler,
// Hochbruck & Ostermann 2010, Acta Numerica 19:209). The drag coefficient k carries the drag law's
// non-linear dependence on the slip at the start of the step. The same holds for the spin under the
// fluid torque T = c_t (omega_f/2 - omega_p) with h = dt c_t/I.
#pragma once

#include <cmath>

namespace jkrflow {
namespace drag {

enum class Integration { explicit_verlet, exponential };

/// phi(h) = (1 - e^{-h})/h for h = dt/tau >= 0: 1 at h = 0 (Verlet's own kick), 1/h for h >> 1
/// (the particle reaches its terminal slip within the step).
inline double relaxation_factor(double h) { return h > 0.0 ? -std::expm1(-h) / h : 1.0; }

/// The fluid force a step applies under the exponential scheme, for one component, from the law's
/// fluid force F_fluid and the particle's total force F_total (fluid + other): what makes Verlet's
/// kick of the total the exact relaxation, phi F_total - F_other = F_fluid - (1 - phi) F_total
/// (written so that phi = 1 returns F_fluid bit for bit). It is what the fluid receives back, so
/// the momentum of particles and fluid together is kept: the share (phi - 1) F_other is the drag
/// that opposes the other forces within the step.
inline double exponential_fluid_force(double phi, double F_fluid, double F_total)
{
  return F_fluid - (1.0 - phi) * F_total;
}

}  // namespace drag
}  // namespace jkrflow
