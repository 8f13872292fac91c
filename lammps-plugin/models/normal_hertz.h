// Hertz normal contact (Hertz 1882), the law without adhesion: a = sqrt(R delta),
// F = 4Ea^3/(3R) = (4/3) E sqrt(R) delta^(3/2) while the spheres overlap.
#pragma once

#include "normal_law.h"

#include <cmath>

namespace jkrflow {
namespace contact {
namespace normal {

struct Hertz {
  static constexpr const char *name = "hertz";
  static constexpr int id = 1;
  static constexpr bool adhesive = false;   // does not use gamma
  static constexpr bool hertz_without_adhesion = true;   // at gamma = 0 its force is Hertz's
  static constexpr bool rolling_resistance = false;      // uses hysteresis (Krijt's rolling, for JKR)
  // The last contact radius, kept in slot 2 (slots 0 and 1 unused), where earlier versions kept
  // it: restart files of gamma = 0 contacts read the same.
  static constexpr int A_PREV = 2;
  static constexpr int slots = A_PREV + 1;

  __attribute__((always_inline)) static inline bool normal(const Material &m, double delta, double R, bool advance,
                                                           bool want_energy, int &touch, double *h, State &s)
  {
    if (delta <= 0.0) {
      if (touch && advance) {
        touch = 0;
        clear(h);
      }
      return false;
    }
    if (advance) touch = 1;
    s.a = std::sqrt(R * delta);
    s.a_prev = h[A_PREV];
    if (advance) h[A_PREV] = s.a;
    s.fne = 4.0 * m.E * s.a * delta / 3.0;
    s.Fc = s.a0 = s.roll = 0.0;
    s.energy = want_energy ? 0.4 * s.fne * delta : 0.0;
    return true;
  }
  static double extra_cutoff(const Material &, double) { return 0.0; }
  static double pull_off_force(const Material &, double) { return 0.0; }
  static double equilibrium_overlap(const Material &, double) { return 0.0; }
  static double equilibrium_stiffness(const Material &, double) { return 0.0; }
  static double sticking_velocity(const Material &, double, double) { return 0.0; }
};

}  // namespace normal
}  // namespace contact
}  // namespace jkrflow
