// The fluid force on one particle, the one entry point of the fluid laws: a fluid sample and a
// particle in, force, torque, drag coefficient and Reynolds number out. Drag (drag.h) by the law of
// the table below, shear and rotational lift and the fluid torque (lift.h), buoyancy. fix
// fluid/force calls it for every particle and keeps the interval sums; the unit tests call it too.
// Pure functions of plain numbers.
#pragma once

#include "drag.h"
#include "lift.h"

#include <cmath>
#include <cstring>
#include <string>

namespace jkrflow {
namespace fluid {

/// The drag laws (fix fluid/force drag NAME).
enum class Drag { none, stokes, schiller_naumann, bso };

/// What a drag law is: its keyword, the Reynolds number it takes, and its factor at zero slip
/// relative to Stokes drag (k(w -> 0)/(3 pi mu d)), which sets the particle response time
/// tau_p = rho_p d^2/(18 mu factor) that the time-step checks use.
struct DragLaw {
  Drag kind;
  const char *name;
  const char *reynolds;                       // the Re convention, for the doc and messages
  double (*zero_slip_factor)(double alpha);   // 0: no drag (no response time)
};

inline double no_drag_factor(double) { return 0.0; }
inline double stokes_factor(double) { return 1.0; }
/// BSO at zero slip: alpha_f^2 F(phi, 0), F(phi, 0) = 1 for phi <= 0.01 and F0(phi) above.
inline double bso_factor(double alpha) { return alpha * alpha * drag::bso_coefficients(1.0 - alpha).L0; }

inline constexpr DragLaw drag_laws[] = {
  {Drag::bso, "bso", "Re = rho_f alpha_f |w| d/(2 mu) (radius-based, superficial)", bso_factor},
  {Drag::schiller_naumann, "schiller_naumann", "Re_p = d |w|/nu", stokes_factor},
  {Drag::stokes, "stokes", "none (Re-independent)", stokes_factor},
  {Drag::none, "none", "none", no_drag_factor},
};

/// The entry of a law by keyword (nullptr if there is none).
inline const DragLaw *find_drag_law(const char *name)
{
  for (const DragLaw &l : drag_laws)
    if (std::strcmp(l.name, name) == 0) return &l;
  return nullptr;
}

/// The keywords, for error messages: "bso, schiller_naumann, stokes, none".
inline std::string drag_law_names()
{
  std::string s;
  for (const DragLaw &l : drag_laws) s += (s.empty() ? "" : ", ") + std::string(l.name);
  return s;
}

/// The entry of a law by kind.
inline const DragLaw &drag_law(Drag kind)
{
  for (const DragLaw &l : drag_laws)
    if (l.kind == kind) return l;
  return drag_laws[0];
}

/// The fluid and which terms are on. Its density and viscosity are fixed at construction, with the
/// constants derived from them (one multiplication per particle instead of a division), so that
/// no path can change one without the others.
struct Fluid {
  Fluid(double rho_f, double mu_f)
      : rho(rho_f), mu(mu_f), nu(mu_f / rho_f), inv_nu(rho_f / mu_f), three_pi_mu(3.0 * lift::pi * mu_f),
        re_bso(rho_f / (2.0 * mu_f))
  {
  }
  const double rho, mu, nu;
  const double inv_nu;        // 1/nu
  const double three_pi_mu;   // Stokes drag per diameter
  const double re_bso;        // rho/(2 mu): BSO's Re = re_bso alpha |w| d
  bool shear = true, rotation = true, torque = true;   // shear lift, rotational lift, fluid torque
  double coeff_tol = 0.0;     // lift/torque coefficients kept within this relative window (lift.h)
  bool buoyancy = false;
  double g[3] = {0.0, 0.0, 0.0};
};

/// The fluid at the particle: velocity, vorticity curl u, volume fraction (values, so that they
/// stay in registers in the caller's loop).
struct Sample {
  double u[3], omega[3];
  double alpha;
};

/// What one particle keeps between calls: the BSO coefficients of its last alpha_f and its lift
/// and torque coefficients, recomputed only when what they depend on has changed.
struct Kept {
  drag::BSO bso = unset_bso();
  lift::Coefficients lift;

  /// BSO coefficients before a particle's first sample: phi is NaN, which equals no sample's phi,
  /// so the first call computes them whatever its alpha_f.
  static drag::BSO unset_bso()
  {
    drag::BSO c;
    c.phi = NAN;
    return c;
  }
};

/// What the fluid does to the particle besides its force F and torque T.
struct Result {
  double k;         // drag coefficient: F_drag = k (u_f - v_p)
  double Re_p;      // d |w|/nu
  bool refreshed;   // the lift and torque coefficients were recomputed
};

/// The force F and torque T on a sphere of diameter d with velocity v and spin omega_p in the
/// sample s. DRAG and LIFT (any of the lift and torque terms on) are fixed per run, so that a run
/// compiles only its own terms. bso_fixed: the BSO coefficients when every particle sees the same
/// alpha_f (nullptr: each particle's, in kept). (F and T are the caller's arrays, not members of
/// Result, so that they stay in registers in the caller's loop.)
template <Drag DRAG, bool LIFT>
__attribute__((always_inline)) inline void force(const Fluid &fl, const Sample &s, double d, const double *v,
                                                 const double *omega_p, const drag::BSO *bso_fixed, Kept &kept,
                                                 double *F, double *T, Result &r)
{
  const double w[3] = {s.u[0] - v[0], s.u[1] - v[1], s.u[2] - v[2]};
  const double w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  const double wm = std::sqrt(w2);
  r.Re_p = d * wm * fl.inv_nu;
  r.refreshed = false;
  double k = 0.0;
  if (DRAG != Drag::none) {
    k = fl.three_pi_mu * d;
    if (DRAG == Drag::bso) {
      // The coefficients depend on phi only, which a coupled sample changes once per exchange.
      const double phi = 1.0 - s.alpha;
      if (!bso_fixed && kept.bso.phi != phi) kept.bso = drag::bso_coefficients(phi);
      const drag::BSO &c = bso_fixed ? *bso_fixed : kept.bso;
      k *= s.alpha * s.alpha * drag::bso(c, fl.re_bso * s.alpha * wm * d);
    } else if (DRAG == Drag::schiller_naumann) {
      k *= drag::schiller_naumann(r.Re_p);
    }
  }
  r.k = k;
  for (int c = 0; c < 3; c++) F[c] = DRAG != Drag::none ? k * w[c] : 0.0;
  if (LIFT) {
    const double Om[3] = {0.5 * s.omega[0] - omega_p[0], 0.5 * s.omega[1] - omega_p[1],
                          0.5 * s.omega[2] - omega_p[2]};
    const double om2 = s.omega[0] * s.omega[0] + s.omega[1] * s.omega[1] + s.omega[2] * s.omega[2];
    const double Om2 = Om[0] * Om[0] + Om[1] * Om[1] + Om[2] * Om[2];
    lift::Coefficients &lc = kept.lift;
    if (!lift::holds(lc, w2, om2, Om2, d, fl.nu)) {
      lc = lift::coefficients(w2, om2, Om2, d, fl.rho, fl.mu, fl.nu, fl.coeff_tol, fl.shear, fl.rotation, fl.torque);
      r.refreshed = true;
    }
    // c_s (w x omega_f) + c_r (Omega x w) as one cross product: w x (c_s omega_f - c_r Omega).
    const double q[3] = {lc.shear * s.omega[0] - lc.rotation * Om[0], lc.shear * s.omega[1] - lc.rotation * Om[1],
                         lc.shear * s.omega[2] - lc.rotation * Om[2]};
    F[0] += w[1] * q[2] - w[2] * q[1];
    F[1] += w[2] * q[0] - w[0] * q[2];
    F[2] += w[0] * q[1] - w[1] * q[0];
    for (int c = 0; c < 3; c++) T[c] = lc.torque * Om[c];
  } else {
    T[0] = T[1] = T[2] = 0.0;
  }
  if (fl.buoyancy) {
    const double m_f = fl.rho * lift::pi / 6.0 * d * d * d;   // the displaced fluid
    for (int c = 0; c < 3; c++) F[c] -= m_f * fl.g[c];
  }
}

}  // namespace fluid
}  // namespace jkrflow
