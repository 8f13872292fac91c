// JKR normal contact law (Johnson, Kendall & Roberts 1971): pure functions of plain numbers, no LAMMPS types.
// Used by pair_style jkr/rolling, fix wall/jkr and the unit tests alike.
//
// Conventions: R effective radius, E effective modulus 1/E = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j,
// gamma the surface energy density (work of adhesion 2*gamma), delta the overlap (negative when
// separated), a the contact radius. Forces are repulsive-positive.
#pragma once

#include <cmath>

namespace jkrflow {
namespace jkr {

constexpr double pi = 3.14159265358979323846;

/// Effective modulus of two elastic bodies (a rigid wall: pass E_j = +inf).
inline double effective_modulus(double Ei, double nui, double Ej, double nuj)
{
  return 1.0 / ((1.0 - nui * nui) / Ei + (1.0 - nuj * nuj) / Ej);
}

/// Effective radius 1/R = 1/r_i + 1/r_j (a plane wall: pass r_j = +inf).
inline double effective_radius(double ri, double rj)
{
  return std::isinf(rj) ? ri : ri * rj / (ri + rj);
}

/// Characteristic values of one contact, computed once per contact (they depend on R, E, gamma only).
struct Scales {
  double Fc;      // pull-off force 3*pi*gamma*R
  double a0;      // equilibrium contact radius (F = 0)
  double deltaC;  // critical overlap: a contact breaks when delta < -deltaC
};

/// The pull-off force Fc = 3 pi gamma R, the largest tension of a JKR contact (doc/physics.md 1.2).
inline double pull_off_force(double R, double gamma) { return 3.0 * pi * gamma * R; }

inline Scales scales(double R, double E, double gamma)
{
  Scales s;
  s.Fc = pull_off_force(R, gamma);
  s.a0 = std::cbrt(9.0 * pi * gamma * R * R / E);
  s.deltaC = s.a0 * s.a0 / (2.0 * std::cbrt(6.0) * R);
  return s;
}

/// Overlap for a contact radius: delta(a) = a^2/R - 2*sqrt(pi*gamma*a/E).
inline double overlap(double a, double R, double E, double gamma)
{
  return a * a / R - 2.0 * std::sqrt(pi * gamma * a / E);
}

/// Elastic JKR force for a contact radius: 4Ea^3/(3R) - 4*sqrt(pi*gamma*E)*a^(3/2).
inline double force(double a, double R, double E, double gamma)
{
  return 4.0 * E * a * a * a / (3.0 * R) - 4.0 * std::sqrt(pi * gamma * E) * a * std::sqrt(a);
}

/// Contact radius for an overlap: the physical root of the JKR quartic, in closed form.
/// Valid for -deltaC <= delta (the stable branch); gamma > 0.
inline double contact_radius(double delta, double R, double E, double gamma)
{
  const double R2 = R * R, R3 = R2 * R, R4 = R2 * R2, E3 = E * E * E;
  const double d2 = delta * delta, d3 = d2 * delta;
  const double g2R4E = gamma * gamma * R4 * E;
  const double pi2 = pi * pi;
  const double t1 = 27.0 * pi2 * g2R4E;
  const double t2 = 8.0 * d3 * R3 * E3;
  const double t3 = 3.0 * std::sqrt(3.0) * pi * std::sqrt(g2R4E * (t1 + 16.0 * d3 * R3 * E3));
  const double t4 = std::cbrt(t1 + t2 + t3);
  const double t5 = 4.0 * d2 * R2 * E / t4 + t4 / E;
  const double C = (4.0 * delta * R + 2.0 * t5) / 3.0;
  const double sC = std::sqrt(C);
  return 0.5 * (sC + std::sqrt(4.0 * delta * R - C + 8.0 * pi * gamma * R2 / (E * sC)));
}

/// Warm-start state of the contact-radius solve, kept per contact between steps.
struct RadiusState {
  double s;      // sqrt(a/a0) of the last solve (<= 6^(-1/3): none yet)
  double q;      // the q of that solve
  double dsdq;   // ds/dq there (for the first-order predictor of the next solve)
};

/// Ratio s = sqrt(a/a0) for an overlap: the stable root of f(s) = 2s^4 - (4/3)s - q = 0,
/// q = (delta/deltaC)/6^(1/3) (the JKR relation in normalised form). Starts from the last solve
/// moved on by ds/dq (so that one step usually suffices), or from an upper bound of the root when
/// there is none. Halley steps (cubic convergence) where they are safe, Newton steps near the
/// branch point (f' -> 0); f is convex, so Newton converges monotonically from above. One
/// division per step; no cbrt and no sqrt, unlike the closed form.
inline double radius_ratio(double delta_over_deltaC, RadiusState &st)
{
  constexpr double s_branch = 0.5503212081491045;    // 6^(-1/3): delta = -deltaC
  constexpr double inv_cbrt6 = 0.5503212081491045;
  constexpr double tol = 1e-15;                      // relative error left in s
  const double q = delta_over_deltaC * inv_cbrt6;
  double s;
  if (st.s > s_branch) {
    s = st.s + (q - st.q) * st.dsdq;
    if (!(s > s_branch)) s = st.s;
  } else {
    // An upper bound of the root: for s >= 1, 2s^4 - (4/3)s >= (2/3)s^4.
    const double b = std::sqrt(std::sqrt(1.5 * std::fabs(q)));
    s = b > 1.0 ? b : 1.0;
  }
  double dsdq = 0.0;
  for (int it = 0; it < 100; it++) {
    const double s2 = s * s, s3 = s2 * s;
    const double f = 2.0 * s3 * s - 4.0 / 3.0 * s - q;
    const double fp = 8.0 * s3 - 4.0 / 3.0;
    const double ffpp = f * 24.0 * s2;
    double ds;
    bool cubic = false;
    if (fp > 0.0 && ffpp < fp * fp) {                 // Halley: 2 f f' / (2 f'^2 - f f'')
      const double inv = 1.0 / (2.0 * fp * fp - ffpp);
      dsdq = 2.0 * fp * inv;                          // = 1/f' to O(f): enough for a predictor
      ds = f * dsdq;
      cubic = true;
    } else {
      dsdq = 1.0 / fp;
      ds = f * dsdq;
    }
    s -= ds;
    if (!(s > s_branch)) {                            // at (or numerically past) the branch point
      s = s_branch;
      dsdq = 0.0;
      break;
    }
    // Error left after the step: about c ds^2 (Newton) or c^2 |ds|^3 (Halley), c = f''/(2f').
    const double ads = std::fabs(ds), g = 12.0 * s2 * ads;   // g = c |ds| f'
    if (cubic ? g * g * ads < tol * s * fp * fp : g * ads < tol * s * fp) break;
  }
  st.s = s;
  st.q = q;
  st.dsdq = dsdq;
  return s;
}

/// The same without a warm start (tests, diagnostics).
inline double radius_ratio(double delta_over_deltaC)
{
  RadiusState st{0.0, 0.0, 0.0};
  return radius_ratio(delta_over_deltaC, st);
}

/// Elastic energy stored in a JKR contact at a/a0 = x, relative to the moment it formed
/// (delta = 0, x = (2/3)^(2/3)): U = int F d(delta) = 4*6^(1/3) Fc deltaC [x^5 4/5 - x^3.5 4/3 + x^2/3]
/// minus its value at formation. It rises to +W = 0.93550 Fc deltaC at the break (delta = -deltaC),
/// the energy the hysteresis dissipates.
inline double energy(double x, double Fc, double deltaC)
{
  constexpr double c = 4.0 * 1.8171205928321397;   // 4 * 6^(1/3)
  constexpr double u_formed = -0.11647739529817305;   // [..] at x = (2/3)^(2/3)
  const double x2 = x * x;
  return c * Fc * deltaC * (0.8 * x2 * x2 * x - 4.0 / 3.0 * x2 * x * std::sqrt(x) + x2 / 3.0 - u_formed);
}

/// Contact stiffness dF/d(delta) at the equilibrium a = a0: 1.8 Fc / (6^(1/3) deltaC); it sets the
/// period of a stuck pair's oscillation, 2 pi sqrt(m*/k).
inline double equilibrium_stiffness(double Fc, double deltaC) { return 1.8 * Fc / (1.8171205928321397 * deltaC); }

/// Equilibrium overlap delta(a0) = 6^(1/3)(2 - 4/3) deltaC = 1.2114 deltaC (F = 0, a = a0): the
/// overlap of a stuck pair at rest.
inline double equilibrium_overlap(double deltaC) { return 1.8171205928321397 * (2.0 / 3.0) * deltaC; }

/// Separation work W = int_{-deltaC}^{0} |F| d(delta) = 0.93550 Fc deltaC: what a contact that
/// formed at delta = 0 and broke at -deltaC (a/a0 = 6^(-2/3)) has taken from the motion.
inline double separation_work(double Fc, double deltaC) { return energy(0.3028534321386899, Fc, deltaC); }

}  // namespace jkr
}  // namespace jkrflow
