// The normal part of a contact as a policy: each normal law (normal_hertz.h, normal_jkr.h,
// normal_dmt.h) is a struct of static functions with the interface below. models/contact.h
// composes damping, the tangential spring and rolling resistance around whichever law it is given;
// normal_laws.h lists the laws a keyword can choose. A law carries its own forming and breaking
// rule, pull-off force, equilibrium overlap, sticking velocity, extra cut-off and history slots.
//
//   struct Law {
//     static constexpr const char *name;   // the keyword value (pair_style jkr/rolling normal NAME)
//     static constexpr int id;             // stable number written to restart files
//     static constexpr bool adhesive;      // whether it uses the surface energy gamma
//     static constexpr int slots;          // history slots of the normal part (at most NORMAL_SLOTS)
//     // Form, keep or break the contact at overlap delta (negative: apart) and give its normal state;
//     // false when there is no contact. advance = false only reads touch and h.
//     static bool normal(const Material &, double delta, double R, bool advance, bool want_energy,
//                        int &touch, double *h, normal::State &);
//     static double extra_cutoff(const Material &, double R);          // held beyond r_i + r_j
//     static double pull_off_force(const Material &, double R);
//     static double equilibrium_overlap(const Material &, double R);   // F = 0; 0 without adhesion
//     static double equilibrium_stiffness(const Material &, double R); // dF/d delta there; 0: none
//     static double sticking_velocity(const Material &, double R, double meff);   // undamped, head-on
//   };
#pragma once

#include "damping.h"

namespace jkrflow {
namespace contact {

/// Material of a contact (one type pair, or a particle type against a wall), fixed at init.
struct Material {
  double E = 0.0;           // effective modulus
  double G = 0.0;           // effective shear modulus
  double beta = 0.0;        // damping parameter of the restitution coefficient (0: undamped)
  double mu = 0.0;          // sliding friction coefficient
  double gamma = 0.0;       // surface energy density (0: no adhesion, no rolling resistance)
  double hysteresis = 0.0;  // adhesion hysteresis Delta gamma / gamma (sets xi_crit)
  // Contact size of the damping stiffnesses (damping::Size: the paper's eq. 16 by default)
  damping::Size damping_size = damping::Size::hertz;
  // Damping coefficients per sqrt(a_d m*): eta_n = damp_n sqrt(a_d m*) (S_n = 2E a_d), eta_t =
  // damp_t sqrt(a_d m*) (S_t = 8G a_d); set by finish().
  double damp_n = 0.0, damp_t = 0.0;

  /// Derive the precomputed members once E, G and beta are set.
  void finish()
  {
    damp_n = damping::coefficient(beta, 2.0 * E, 1.0);
    damp_t = damping::coefficient(beta, 8.0 * G, 1.0);
  }
};

// History of one contact (doubles): the normal law's slots, then the tangential and the rolling
// displacements. The block is the same for every law, so that a contact's history keeps its
// layout whichever law a run uses (and restart files keep theirs).
constexpr int NORMAL_SLOTS = 5;
enum : int {
  H_SHEAR = NORMAL_SLOTS,       // tangential displacement of i relative to j, 3 components
  H_ROLL = NORMAL_SLOTS + 3,    // rolling displacement, 3 components
  HISTORY_SIZE = NORMAL_SLOTS + 6
};

/// Clear the history of a contact that has broken (a new contact starts from zero).
inline void clear(double *h)
{
  for (int k = 0; k < HISTORY_SIZE; k++) h[k] = 0.0;
}

namespace normal {

/// What the normal law hands to the rest of the contact.
struct State {
  double a;        // contact radius (sets the tangential stiffness S_t = 8Ga)
  double a_prev;   // contact radius at the last step (the tangential spring shrinks with a)
  double fne;      // elastic normal force (repulsive positive)
  double Fc;       // pull-off force: the Coulomb limit is mu |F_ne + 2 Fc| (Thornton 1991)
  double a0;       // equilibrium contact radius of the rolling resistance (0: none)
  double roll;     // (a/a0)^(3/2): k_r = 4 Fc roll (Krijt et al. 2014)
  double energy;   // elastic energy of the normal part (when asked for)
};

}  // namespace normal
}  // namespace contact
}  // namespace jkrflow
