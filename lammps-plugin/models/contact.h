// One contact of the paper's model (doc/pair_jkr_rolling.rst): a normal law (a policy of
// normal_law.h: JKR with hysteresis by default), viscoelastic damping, a tangential spring-dashpot
// with the adhesive Coulomb limit, and Krijt rolling resistance, composed around it. Plain numbers
// and arrays only: pair_style jkr/rolling (sphere-sphere), fix wall/jkr (sphere-wall) and the unit
// tests all call evaluate().
#pragma once

#include "damping.h"
#include "friction.h"
#include "jkr_contact.h"
#include "normal_law.h"
#include "rolling.h"
#include "stiffness.h"

#include <cmath>

namespace jkrflow {
namespace contact {

/// The material of a contact between body i and body j (a rigid wall: E_j = inf), from the
/// input values: effective moduli 1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j and
/// 1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j; with a stiffness reduction factor f both moduli are scaled
/// by f and gamma by f^(2/5) (the sticking velocity is kept).
inline Material make_material(double Ei, double nui, double Ej, double nuj, double e, double mu, double gamma,
                              double hysteresis, double f, damping::Size damping_size = damping::Size::hertz)
{
  Material law;
  law.damping_size = damping_size;
  law.E = jkr::effective_modulus(f * Ei, nui, f * Ej, nuj);
  law.G = friction::effective_shear_modulus(friction::shear_modulus(f * Ei, nui), nui,
                                            friction::shear_modulus(f * Ej, nuj), nuj);
  law.beta = damping::beta(e);
  law.mu = mu;
  law.gamma = stiffness::reduced_surface_energy(gamma, f);
  law.hysteresis = hysteresis;
  law.finish();
  return law;
}

/// Geometry and kinematics of a contact between body i and body j (a wall: r_j = 0, v_j = w_j = 0).
struct Kinematics {
  double n[3];      // unit normal from j to i
  double delta;     // overlap r_i + r_j - distance (negative: apart)
  double R;         // effective radius
  double meff;      // effective mass
  double ri, rj;    // lever arms: centre of i (j) to the contact point (adding up to the distance)
  double v[3];      // v_i - v_j
  double wsum[3];   // ri w_i + rj w_j (with the lever arms above)
  double wdiff[3];  // w_i - w_j
};

/// Forces and torques of a contact, and what compute pair/local reports.
struct Result {
  double f[3];      // force on i (j gets -f)
  double ti[3];     // torque on i
  double tj[3];     // torque on j
  double fne;       // elastic normal force (repulsive positive)
  double fn;        // total normal force, damping included
  double ft;        // magnitude of the tangential force (when sliding, or when advance = false)
  double flim;      // sliding limit mu_s |F_ne + 2 Fc|
  double a;         // contact radius
  double mroll;     // magnitude of the rolling torque (when advance = false)
  double energy;    // elastic energy stored in the contact (normal, tangential and rolling springs)
};

namespace detail {
inline double dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline void cross(const double *a, const double *b, double *c)
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
// Rotate a stored tangent vector into the current tangent plane, keeping its length. The normal
// turns little per step, so the rescaling factor 1/sqrt(1 - eps), eps = (h.n)^2/|h|^2, takes its
// series (error below 1e-16 for eps < 1e-5) and a square root only when the turn is large.
inline void to_tangent_plane(double *h, const double *n)
{
  const double hn = dot(h, n);
  if (hn == 0.0) return;
  const double h2 = dot(h, h);
  const double eps = hn * hn / h2;
  double scale;
  if (eps < 1e-5) scale = 1.0 + eps * (0.5 + 0.375 * eps);
  else if (eps < 1.0) scale = 1.0 / std::sqrt(1.0 - eps);
  else scale = 0.0;   // parallel to the normal: no tangential part left
  for (int c = 0; c < 3; c++) h[c] = (h[c] - hn * n[c]) * scale;
}
// Project a stored tangent vector onto the current tangent plane (its length shrinks by the
// square of the normal's turn per step: below what a rolling contact notices).
inline void project_to_tangent_plane(double *h, const double *n)
{
  const double hn = dot(h, n);
  for (int c = 0; c < 3; c++) h[c] -= hn * n[c];
}
}  // namespace detail

/// Evaluate one contact with the normal law NORMAL. touch and h are the contact's state: advance =
/// true moves them on by dt (the force computation of a step); advance = false only reads them
/// (single(), diagnostics). The force computation of a run's setup passes dt = 0 with advance =
/// true, as LAMMPS's granular styles do: contacts form and break with the geometry, but the
/// time-integrated displacements (tangential, rolling) do not advance, so a run boundary does not
/// add a step of slip. Returns false when the bodies are not in contact (nothing to apply).
/// DAMPED = false compiles the damping out for scenes that have none.
template <class NORMAL, bool DAMPED>
__attribute__((always_inline)) inline bool evaluate(const Material &law, const Kinematics &k, double dt, bool advance,
                                                    bool want_energy, int &touch, double *h, Result &out)
{
  using detail::cross;
  using detail::dot;
  const double *n = k.n;

  normal::State ns{};
  if (!NORMAL::normal(law, k.delta, k.R, advance, want_energy, touch, h, ns)) return false;
  const double a = ns.a, fne = ns.fne, Fc = ns.Fc, a_prev = ns.a_prev;
  out.energy = ns.energy;

  const double vn = dot(k.v, n);                      // > 0: separating
  double fn = fne;
  // Damping (eqs. 14, 19) with S = 2E a_d, 8G a_d; the tangential spring itself keeps S_t = 8Ga,
  // which holds an adhesive contact in tension as the Coulomb limit |F_ne + 2Fc| allows.
  const double sqrt_am =
      DAMPED ? std::sqrt(damping::damping_radius(law.damping_size, a, k.R, k.delta) * k.meff) : 0.0;
  if (DAMPED) fn -= law.damp_n * sqrt_am * vn;

  double f[3] = {fn * n[0], fn * n[1], fn * n[2]};
  double ti[3] = {0.0, 0.0, 0.0}, tj[3] = {0.0, 0.0, 0.0};
  out.ft = out.flim = out.mroll = 0.0;

  // --- tangential spring-dashpot at the contact point, capped by the sliding limit
  if (law.mu > 0.0) {
    double wxn[3];
    cross(k.wsum, n, wxn);
    const double vt[3] = {k.v[0] - vn * n[0] - wxn[0], k.v[1] - vn * n[1] - wxn[1],
                          k.v[2] - vn * n[2] - wxn[2]};
    double xi[3] = {h[H_SHEAR], h[H_SHEAR + 1], h[H_SHEAR + 2]};
    detail::to_tangent_plane(xi, n);
    // Unloading (a shrinks): the displacement shrinks with a, so that the spring, whose stiffness
    // falls with a, cannot hand back more energy than it took (Walton; LAMMPS mindlin_rescale).
    if (advance) {
      const double shrink = a < a_prev ? a / a_prev : 1.0;
      for (int c = 0; c < 3; c++) xi[c] = xi[c] * shrink + vt[c] * dt;
    }
    const double St = friction::stiffness(law.G, a);
    const double eta = DAMPED ? law.damp_t * sqrt_am : 0.0;
    double ft[3] = {-St * xi[0] - eta * vt[0], -St * xi[1] - eta * vt[1], -St * xi[2] - eta * vt[2]};
    const double ft2 = dot(ft, ft);
    const double flim = friction::limit(law.mu, fne, Fc);
    if (ft2 > flim * flim) {                          // sliding: the spring sits on the limit
      const double r = flim / std::sqrt(ft2);
      const double inv_st = 1.0 / St;
      for (int c = 0; c < 3; c++) {
        ft[c] *= r;
        xi[c] = -ft[c] * inv_st;
      }
      out.ft = flim;
    } else {
      out.ft = advance ? 0.0 : std::sqrt(ft2);        // reported by single() only
    }
    out.flim = flim;
    if (advance)
      for (int c = 0; c < 3; c++) h[H_SHEAR + c] = xi[c];
    if (want_energy) out.energy += 0.5 * St * dot(xi, xi);
    for (int c = 0; c < 3; c++) f[c] += ft[c];
    double nxft[3];
    cross(n, ft, nxft);                               // torque of F_t at the contact point
    for (int c = 0; c < 3; c++) {
      ti[c] = -k.ri * nxft[c];
      tj[c] = -k.rj * nxft[c];
    }
  }

  // --- rolling resistance (laws that give an equilibrium radius a0, with hysteresis only)
  if (ns.a0 > 0.0 && law.hysteresis > 0.0) {
    double vr[3];
    cross(k.wdiff, n, vr);                            // v_r = -R (w_i - w_j) x n
    double xi[3] = {h[H_ROLL], h[H_ROLL + 1], h[H_ROLL + 2]};
    detail::project_to_tangent_plane(xi, n);          // projected (Krijt et al. 2014)
    if (advance)
      for (int c = 0; c < 3; c++) xi[c] -= k.R * vr[c] * dt;
    const double xi_crit = rolling::critical_displacement(ns.a0, law.hysteresis);
    const double xi2 = dot(xi, xi);
    if (xi2 > xi_crit * xi_crit) {                    // past xi_crit the contact rolls
      const double r = xi_crit / std::sqrt(xi2);
      for (int c = 0; c < 3; c++) xi[c] *= r;
    }
    if (advance)
      for (int c = 0; c < 3; c++) h[H_ROLL + c] = xi[c];
    const double kr = rolling::stiffness(Fc, ns.roll);
    double m[3];
    cross(n, xi, m);                                  // M_r = k_r n x xi: opposes w_i - w_j
    for (int c = 0; c < 3; c++) {
      ti[c] += kr * m[c];
      tj[c] -= kr * m[c];
    }
    if (!advance) out.mroll = kr * std::sqrt(dot(xi, xi));   // reported by single() only
    if (want_energy) out.energy += 0.5 * kr * dot(xi, xi) / k.R;   // M dtheta, xi = R theta
  }

  for (int c = 0; c < 3; c++) {
    out.f[c] = f[c];
    out.ti[c] = ti[c];
    out.tj[c] = tj[c];
  }
  out.fne = fne;
  out.fn = fn;
  out.a = a;
  return true;
}

}  // namespace contact
}  // namespace jkrflow
