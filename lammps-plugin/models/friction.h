// Tangential contact (Mindlin 1949; Thornton 1991): shear modulus, spring stiffness and the adhesive
// Coulomb limit of Thornton. Pure functions.
#pragma once

namespace jkrflow {
namespace friction {

/// Shear modulus of an isotropic material.
inline double shear_modulus(double E, double nu) { return E / (2.0 * (1.0 + nu)); }

/// Effective shear modulus of two bodies: 1/G = (2 - nu_i)/G_i + (2 - nu_j)/G_j (rigid wall: G_j = inf).
inline double effective_shear_modulus(double Gi, double nui, double Gj, double nuj)
{
  return 1.0 / ((2.0 - nui) / Gi + (2.0 - nuj) / Gj);
}

/// Tangential spring stiffness S_t = 8 G a.
inline double stiffness(double G, double a) { return 8.0 * G * a; }

/// Sliding limit |F_t| <= mu_s |F_ne + 2 Fc| (Thornton; Fc = 0 without adhesion).
inline double limit(double mu, double fne, double Fc)
{
  const double f = fne + 2.0 * Fc;
  return mu * (f < 0.0 ? -f : f);
}

}  // namespace friction
}  // namespace jkrflow
