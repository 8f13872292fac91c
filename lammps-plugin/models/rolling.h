// Rolling resistance of an adhesive contact (Dominik & Tielens 1995,
// Krijt et al. 2014): a torque M_r = k_r xi on the rolling displacement xi, capped at xi_crit.
#pragma once

namespace jkrflow {
namespace rolling {

/// Rolling stiffness k_r = 4 Fc (a/a0)^(3/2) (torque per rolling displacement).
inline double stiffness(double Fc, double a_over_a0_pow_1_5) { return 4.0 * Fc * a_over_a0_pow_1_5; }

/// Critical rolling displacement xi_crit = (a0/12)(Delta gamma/gamma); past it the contact rolls.
inline double critical_displacement(double a0, double hysteresis) { return a0 * hysteresis / 12.0; }

}  // namespace rolling
}  // namespace jkrflow
