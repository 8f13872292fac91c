// JKR normal contact with hysteresis (Johnson, Kendall & Roberts 1971; the paper's eqs. 10-13):
// a contact forms when the spheres touch (delta = 0) and holds in tension down to delta = -deltaC,
// where the neck breaks (Marshall 2009), so a collision loses the separation work W. With
// gamma = 0 it is the Hertz law exactly. The functions of the law are in jkr_contact.h.
#pragma once

#include "jkr_contact.h"
#include "normal_hertz.h"
#include "normal_law.h"

#include <cmath>

namespace jkrflow {
namespace contact {
namespace normal {

struct JKR {
  static constexpr const char *name = "jkr";
  static constexpr int id = 0;
  static constexpr bool adhesive = true;   // uses gamma
  static constexpr bool hertz_without_adhesion = true;   // at gamma = 0 its force is Hertz's
  static constexpr bool rolling_resistance = true;      // uses hysteresis (Krijt's rolling, for JKR)
  static constexpr int slots = 5;
  enum : int {
    DELTAC = 0,   // critical overlap deltaC of this contact (set when it forms; > 0 marks a JKR contact)
    A0 = 1,       // equilibrium contact radius a0
    S = 2         // warm start of the radius solve (jkr::RadiusState: s, q, ds/dq), 3 values
  };

  __attribute__((always_inline)) static inline bool normal(const Material &m, double delta, double R, bool advance,
                                                           bool want_energy, int &touch, double *h, State &s)
  {
    if (!(m.gamma > 0.0)) return Hertz::normal(m, delta, R, advance, want_energy, touch, h, s);
    double deltaC = h[DELTAC];
    if (!touch || !(deltaC > 0.0)) {
      // Not formed, or held by a history without JKR scales (written while gamma was 0): forms
      // on approach at delta = 0.
      if (delta < 0.0 || !advance) {
        if (touch && advance) {
          touch = 0;
          clear(h);
        }
        return false;
      }
      const jkr::Scales sc = jkr::scales(R, m.E, m.gamma);
      touch = 1;
      h[DELTAC] = deltaC = sc.deltaC;
      h[A0] = sc.a0;
      h[S] = h[S + 1] = h[S + 2] = 0.0;
    } else if (delta < -deltaC) {                      // necking: the contact breaks at -deltaC
      if (advance) {
        touch = 0;
        clear(h);
      }
      return false;
    }
    s.a0 = h[A0];
    s.a_prev = s.a0 * h[S] * h[S];
    jkr::RadiusState st{h[S], h[S + 1], h[S + 2]};
    const double r = jkr::radius_ratio(delta / deltaC, st);   // sqrt(a/a0)
    if (advance) {
      h[S] = st.s;
      h[S + 1] = st.q;
      h[S + 2] = st.dsdq;
    }
    const double x = r * r;
    s.roll = x * r;
    s.Fc = pull_off_force(m, R);
    s.a = s.a0 * x;
    s.fne = 4.0 * s.Fc * s.roll * (s.roll - 1.0);      // F/Fc = 4(x^3 - x^1.5)
    s.energy = want_energy ? jkr::energy(x, s.Fc, deltaC) : 0.0;
    return true;
  }
  static double extra_cutoff(const Material &m, double R)
  {
    return m.gamma > 0.0 ? jkr::scales(R, m.E, m.gamma).deltaC : 0.0;
  }
  static double pull_off_force(const Material &m, double R) { return jkr::pull_off_force(R, m.gamma); }
  static double equilibrium_overlap(const Material &m, double R)
  {
    return m.gamma > 0.0 ? jkr::equilibrium_overlap(jkr::scales(R, m.E, m.gamma).deltaC) : 0.0;
  }
  static double equilibrium_stiffness(const Material &m, double R)
  {
    if (!(m.gamma > 0.0)) return 0.0;
    const jkr::Scales sc = jkr::scales(R, m.E, m.gamma);
    return jkr::equilibrium_stiffness(sc.Fc, sc.deltaC);
  }
  static double sticking_velocity(const Material &m, double R, double meff)
  {
    if (!(m.gamma > 0.0)) return 0.0;
    const jkr::Scales sc = jkr::scales(R, m.E, m.gamma);
    return std::sqrt(2.0 * jkr::separation_work(sc.Fc, sc.deltaC) / meff);
  }
};

}  // namespace normal
}  // namespace contact
}  // namespace jkrflow
