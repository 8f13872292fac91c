// DMT normal contact (Derjaguin, Muller & Toporov 1975): the Hertz force less a constant adhesion,
// the pull-off force 2 pi w R = 4 pi gamma R (work of adhesion w = 2 gamma), acting while the
// spheres overlap. The limit of small, stiff spheres (Tabor parameter << 1), where JKR is that of
// large, soft ones. The contact forms and breaks at delta = 0, so the law is conservative: an
// undamped collision always rebounds, and only damping can make particles stick. The contact radius
// is Hertz's, a = sqrt(R delta); there is no rolling resistance (Krijt's is derived for JKR).
#pragma once

#include "jkr_contact.h"   // jkr::pi
#include "normal_hertz.h"
#include "normal_law.h"

#include <cmath>

namespace jkrflow {
namespace contact {
namespace normal {

struct DMT {
  static constexpr const char *name = "dmt";
  static constexpr int id = 2;
  static constexpr bool adhesive = true;   // uses gamma
  static constexpr bool hertz_without_adhesion = true;   // at gamma = 0 its force is Hertz's
  static constexpr bool rolling_resistance = false;      // uses hysteresis (Krijt's rolling, for JKR)
  static constexpr int slots = Hertz::slots;
  static constexpr double pi = jkr::pi;

  /// Hertz's contact (forming and breaking at delta = 0, a = sqrt(R delta), its history slot) less
  /// the pull-off force.
  __attribute__((always_inline)) static inline bool normal(const Material &m, double delta, double R, bool advance,
                                                           bool want_energy, int &touch, double *h, State &s)
  {
    if (!Hertz::normal(m, delta, R, advance, want_energy, touch, h, s)) return false;
    s.Fc = pull_off_force(m, R);
    s.fne -= s.Fc;
    if (want_energy) s.energy -= s.Fc * delta;   // U(0) = 0 as the contact forms
    return true;
  }
  static double extra_cutoff(const Material &, double) { return 0.0; }
  static double pull_off_force(const Material &m, double R) { return 4.0 * pi * m.gamma * R; }
  /// (4/3) E sqrt(R) delta^(3/2) = 4 pi gamma R: delta = (3 pi gamma sqrt(R)/E)^(2/3).
  static double equilibrium_overlap(const Material &m, double R)
  {
    return std::cbrt(9.0 * pi * pi * m.gamma * m.gamma * R / (m.E * m.E));
  }
  static double equilibrium_stiffness(const Material &m, double R)
  {
    return m.gamma > 0.0 ? 2.0 * m.E * std::sqrt(R * equilibrium_overlap(m, R)) : 0.0;
  }
  static double sticking_velocity(const Material &, double, double) { return 0.0; }
};

}  // namespace normal
}  // namespace contact
}  // namespace jkrflow
