// The JKR law of models/jkr_contact.h against JKR theory (Johnson, Kendall &
// Roberts 1971; the normalised forms F/Fc = 4(x^3 - x^1.5), delta/deltaC = 6^(1/3)(2x^2 - 4/3 x^0.5)).
#include "models/jkr_contact.h"

#include <gtest/gtest.h>

#include <cmath>

namespace jkr = jkrflow::jkr;

namespace {
// Two 10 um spheres: R = 2.5 um, E = 1e8 Pa (effective), gamma = 0.01 J/m^2.
constexpr double R = 2.5e-6, E = 1.0e8, G = 0.01;

// Independent root of delta(a) = delta on the stable branch by Newton's method in long double:
// delta(a) is convex with its minimum -deltaC at the branch point, so Newton from above converges.
double newton_radius(double delta)
{
  const long double r = R, e = E, g = G, pi = 3.141592653589793238462643383279L;
  long double a = std::sqrt(r * std::fabs(delta)) + 2.0L * jkr::scales(R, E, G).a0;
  for (int it = 0; it < 200; it++) {
    const long double f = a * a / r - 2.0L * std::sqrt(pi * g * a / e) - delta;
    const long double df = 2.0L * a / r - std::sqrt(pi * g / (e * a));
    const long double step = f / df;
    a -= step;
    if (std::fabs(step) < 1e-22L * a) break;
  }
  return static_cast<double>(a);
}
}  // namespace

TEST(JkrContact, ClosedFormRadiusMatchesNewtonSolveOfTheQuartic)
{
  const double dc = jkr::scales(R, E, G).deltaC;
  double worst = 0.0;
  for (int k = 0; k <= 2000; k++) {
    // -0.999 deltaC ... 50 deltaC, denser near the branch point.
    const double s = k / 2000.0;
    const double delta = dc * (-0.999 + 50.999 * s * s);
    const double a = jkr::contact_radius(delta, R, E, G);
    const double an = newton_radius(delta);
    worst = std::fmax(worst, std::fabs(a - an) / an);
  }
  EXPECT_LT(worst, 1e-12);   // tolerance from the issue: 1e-12 relative
}

TEST(JkrContact, CharacteristicForces)
{
  const jkr::Scales s = jkr::scales(R, E, G);
  // F(a0) = 0 (equilibrium); the force scale is Fc, so compare to 1e-12 Fc.
  EXPECT_NEAR(jkr::force(s.a0, R, E, G) / s.Fc, 0.0, 1e-12);
  // F(delta = 0) = -(8/9) Fc.
  EXPECT_NEAR(jkr::force(jkr::contact_radius(0.0, R, E, G), R, E, G) / s.Fc, -8.0 / 9.0, 1e-12);
  // F(-deltaC) = -(5/9) Fc: at the branch point the closed form is evaluated just inside it.
  const double a_c = std::cbrt(R * R * jkr::pi * G / (4.0 * E));   // d delta/da = 0
  EXPECT_NEAR(jkr::overlap(a_c, R, E, G) / s.deltaC, -1.0, 1e-12);
  EXPECT_NEAR(jkr::force(a_c, R, E, G) / s.Fc, -5.0 / 9.0, 1e-12);
  // F_min = -Fc at x = a/a0 = 2^(-2/3), where delta = -0.48075 deltaC (5 digits in the literature).
  const double a_min = s.a0 * std::pow(2.0, -2.0 / 3.0);
  EXPECT_NEAR(jkr::force(a_min, R, E, G) / s.Fc, -1.0, 1e-12);
  EXPECT_NEAR(jkr::overlap(a_min, R, E, G) / s.deltaC, -0.48075, 5e-6);
  EXPECT_NEAR(jkr::contact_radius(jkr::overlap(a_min, R, E, G), R, E, G) / a_min, 1.0, 1e-12);
}

TEST(JkrContact, SeparationWorkAndStickingVelocity)
{
  // W = integral of |F| from -deltaC to 0 = 0.93550 Fc deltaC (5 digits); with rho = 2500 and
  // m* = m/2 for two 10 um spheres, v_s = sqrt(2W/m*) = 0.07092 m/s (4 digits, JKR theory).
  const jkr::Scales s = jkr::scales(R, E, G);
  // Integrate in a (delta(a) is smooth there) from the branch point a_c to a(0): dW = |F| d delta/da da.
  const double a_c = std::cbrt(R * R * jkr::pi * G / (4.0 * E));
  const double a_0 = jkr::contact_radius(0.0, R, E, G);
  const int n = 20000;   // Simpson
  double W = 0.0;
  for (int k = 0; k <= n; k++) {
    const double a = a_c + (a_0 - a_c) * k / n;
    const double dd = 2.0 * a / R - std::sqrt(jkr::pi * G / (E * a));
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    W += w * std::fabs(jkr::force(a, R, E, G)) * dd;
  }
  W *= (a_0 - a_c) / (3.0 * n);
  EXPECT_NEAR(W / (s.Fc * s.deltaC), 0.93550, 1e-5);
  const double m = 2500.0 * 4.0 / 3.0 * jkr::pi * std::pow(5e-6, 3);
  EXPECT_NEAR(std::sqrt(2.0 * W / (0.5 * m)), 0.07092, 1e-5);
}

TEST(JkrContact, HertzLimit)
{
  // gamma -> 0: the closed form tends to the Hertz radius sqrt(R delta).
  const double delta = 1e-8;
  EXPECT_NEAR(jkr::contact_radius(delta, R, E, 1e-14) / std::sqrt(R * delta), 1.0, 1e-5);
  EXPECT_DOUBLE_EQ(jkr::effective_modulus(2e8, 0.0, 2e8, 0.0), 1e8);
  EXPECT_DOUBLE_EQ(jkr::effective_radius(5e-6, INFINITY), 5e-6);
}

TEST(JkrContact, WarmStartedSolveMatchesClosedForm)
{
  // The solver the pair style uses (Halley/Newton on the normalised quartic) against the closed
  // form, cold and warm-started from a neighbouring overlap in either direction, over
  // -0.999 ... 50 deltaC: 1e-12 relative (the closed form's own accuracy).
  const jkr::Scales s = jkr::scales(R, E, G);
  double worst = 0.0;
  for (int k = 0; k <= 2000; k++) {
    const double u = k / 2000.0;
    const double dhat = -0.999 + 50.999 * u * u;
    const double exact = jkr::contact_radius(dhat * s.deltaC, R, E, G);
    worst = std::fmax(worst, std::fabs(s.a0 * std::pow(jkr::radius_ratio(dhat), 2) - exact) / exact);
    for (double step : {-0.05, -1e-3, 1e-3, 0.05}) {
      jkr::RadiusState st{0.0, 0.0, 0.0};
      if (dhat + step < -0.999) continue;
      jkr::radius_ratio(dhat + step, st);   // the previous step's solve
      const double sw = jkr::radius_ratio(dhat, st);
      worst = std::fmax(worst, std::fabs(s.a0 * sw * sw - exact) / exact);
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(JkrContact, StoredEnergyIsTheWorkOfTheForce)
{
  // U(x) = int F d(delta) from formation (delta = 0): zero at formation, -> +W = 0.93550 Fc deltaC at
  // the break (delta = -deltaC, x = 6^(-2/3)), and dU/d(delta) = F along the branch (central
  // differences, 1e-6 relative).
  const jkr::Scales s = jkr::scales(R, E, G);
  const double x_formed = std::pow(2.0 / 3.0, 2.0 / 3.0), x_break = std::pow(6.0, -2.0 / 3.0);
  EXPECT_NEAR(jkr::energy(x_formed, s.Fc, s.deltaC) / (s.Fc * s.deltaC), 0.0, 1e-14);
  EXPECT_NEAR(jkr::energy(x_break, s.Fc, s.deltaC) / (s.Fc * s.deltaC), 0.93550, 1e-5);
  for (double dhat : {-0.7, -0.2, 0.0, 0.5, 3.0, 20.0}) {
    const double h = 1e-5;
    auto U = [&](double d) {
      const double a = jkr::contact_radius(d * s.deltaC, R, E, G);
      return jkr::energy(a / s.a0, s.Fc, s.deltaC);
    };
    const double dU = (U(dhat + h) - U(dhat - h)) / (2.0 * h * s.deltaC);
    const double F = jkr::force(jkr::contact_radius(dhat * s.deltaC, R, E, G), R, E, G);
    EXPECT_NEAR(dU / s.Fc, F / s.Fc, 1e-6 * std::fmax(1.0, std::fabs(F / s.Fc))) << "delta/deltaC = " << dhat;
  }
}
