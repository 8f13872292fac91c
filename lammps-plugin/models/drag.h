// Drag laws (Benyahia, Syamlal & O'Brien 2006; Schiller & Naumann 1933; Stokes): pure functions. Each returns the factor F of the force
// F_d = 3 pi mu d alpha_f^2 F (u_f - v_p) (BSO, MFiX's DES form) or F_d = 3 pi mu d F (u_f - v_p)
// (single-particle laws), so that F = 1 is Stokes drag.
#pragma once

#include <cmath>

namespace jkrflow {
namespace drag {

/// Stokes: F = 1.
inline double stokes() { return 1.0; }

/// Schiller-Naumann: C_D = max(0.44, 24(1 + 0.15 Re_p^0.687)/Re_p), Re_p = d|w|/nu; as a factor of
/// Stokes drag, F = C_D Re_p / 24.
inline double schiller_naumann(double Re_p)
{
  const double f = 1.0 + 0.15 * std::pow(Re_p, 0.687);
  const double newton = 0.44 * Re_p / 24.0;
  return f > newton ? f : newton;
}

/// Coefficients of the Benyahia-Syamlal-O'Brien (2006) fit for one solid fraction phi: they depend
/// on phi only, so a particle whose fluid sample is frozen over a coupling interval computes them
/// once per interval. Both regimes in one form: F = L0 + Re (L1 + Re L2) up to Re_switch, F2 + F3 Re
/// above (dilute: L0 = 1, L1 = 3/8, L2 = 0, Re_switch = Re_T1; else L0 = F0, L1 = 0, L2 = F1,
/// Re_switch = Re_T2; the same numbers as the fit's two forms, bit for bit).
struct BSO {
  double phi = 0.0;
  double L0 = 1.0, L1 = 0.375, L2 = 0.0, F2 = 1.0, F3 = 0.375, Re_switch = HUGE_VAL;
};

inline BSO bso_coefficients(double phi)
{
  BSO c;
  c.phi = phi;
  if (!(phi > 0.01)) {
    // Dilute limit: F = 1 + 3Re/8 up to Re_T1, then F2 + F3 Re (continuous with it at Re_T1).
    const double w = std::exp(-10.0 * (0.4 - phi) / phi);   // phi > 0: smooth weight; -> 0 as phi -> 0
    const double sp = std::sqrt(phi / 2.0), lp = phi > 0.0 ? phi * std::log(phi) : 0.0;
    const double dense = phi > 0.0 ? 10.0 * phi / std::pow(1.0 - phi, 3) : 0.0;
    c.F2 = (1.0 - w) * (1.0 + 3.0 * sp + 135.0 / 64.0 * lp + 17.89 * phi) /
               (1.0 + 0.681 * phi - 11.03 * phi * phi + 15.41 * phi * phi * phi) + w * dense;
    c.F3 = 0.9351 * phi + 0.03667;
    c.Re_switch = (c.F2 - 1.0) / (3.0 / 8.0 - c.F3);   // Re_T1
    return c;
  }
  const double w = phi < 0.4 ? std::exp(-10.0 * (0.4 - phi) / phi) : 1.0;
  const double dense = 10.0 * phi / std::pow(1.0 - phi, 3);
  const double sp = std::sqrt(phi / 2.0), lp = phi * std::log(phi);
  double F0, F1;
  if (phi < 0.4) {
    F0 = (1.0 - w) * (1.0 + 3.0 * sp + 135.0 / 64.0 * lp + 17.14 * phi) /
               (1.0 + 0.681 * phi - 8.48 * phi * phi + 8.16 * phi * phi * phi) + w * dense;
    c.F2 = (1.0 - w) * (1.0 + 3.0 * sp + 135.0 / 64.0 * lp + 17.89 * phi) /
               (1.0 + 0.681 * phi - 11.03 * phi * phi + 15.41 * phi * phi * phi) + w * dense;
  } else {
    F0 = c.F2 = dense;
  }
  F1 = phi <= 0.1 ? std::sqrt(2.0 / phi) / 40.0 : 0.11 + 5.1e-4 * std::exp(11.6 * phi);
  c.F3 = phi < 0.0953 ? 0.9351 * phi + 0.03667 : 0.0673 + 0.212 * phi + 0.0232 / std::pow(1.0 - phi, 5);
  c.L0 = F0;
  c.L1 = 0.0;
  c.L2 = F1;
  c.Re_switch = (c.F3 + std::sqrt(c.F3 * c.F3 - 4.0 * F1 * (F0 - c.F2))) / (2.0 * F1);   // Re_T2
  return c;
}

/// BSO factor F(Re) for the coefficients of one phi; Re = rho_f alpha_f |w| d / (2 mu) (radius-based,
/// superficial).
inline double bso(const BSO &c, double Re)
{
  // Both branches are evaluated and one is selected (no jump): Re sits near the switch in dilute
  // flows, where a branch would be mispredicted half the time.
  const double high = c.F2 + c.F3 * Re;
  const double low = c.L0 + Re * (c.L1 + Re * c.L2);
  return Re <= c.Re_switch ? low : high;
}

inline double bso(double phi, double Re) { return bso(bso_coefficients(phi), Re); }

}  // namespace drag
}  // namespace jkrflow
