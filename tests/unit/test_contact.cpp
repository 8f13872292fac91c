// The assembled contact law of models/contact.h (JKR, Mindlin/Thornton, Krijt): tangential Coulomb limit
// with adhesion (Thornton), Krijt rolling resistance, reduced stiffness. The law is driven here
// as the pair style drives it, one call per time step.
#include "models/contact.h"
#include "models/normal_laws.h"
#include "models/stiffness.h"

#include <gtest/gtest.h>

#include <cmath>

namespace contact = jkrflow::contact;
namespace jkr = jkrflow::jkr;

namespace {
constexpr double r = 5e-6, rho = 2500.0;                  // two 10 um spheres
const double m = rho * 4.0 / 3.0 * jkr::pi * r * r * r;
const double inertia = 0.4 * m * r * r;

contact::Material law(double gamma, double mu, double hysteresis, double e = 1.0)
{
  contact::Material l;
  l.E = 1e8;
  l.G = 1e8 / 2.6;
  l.beta = jkrflow::damping::beta(e);
  l.mu = mu;
  l.gamma = gamma;
  l.hysteresis = hysteresis;
  l.finish();
  return l;
}

// Sphere i above sphere j along z, at overlap delta, with the given velocities.
contact::Kinematics pair(double delta, const double *vrel, const double *wi, const double *wj)
{
  contact::Kinematics k{};
  k.n[2] = 1.0;
  k.delta = delta;
  k.R = r / 2.0;
  k.meff = m / 2.0;
  k.ri = k.rj = r;
  for (int c = 0; c < 3; c++) {
    k.v[c] = vrel[c];
    k.wsum[c] = r * wi[c] + r * wj[c];
    k.wdiff[c] = wi[c] - wj[c];
  }
  return k;
}
}  // namespace

TEST(Contact, SlidingLimitWithAdhesionIsRespectedAtEveryStep)
{
  // A held contact sheared at a constant tangential speed: the tangential force grows with the
  // spring and then sits on mu |F_ne + 2 Fc| (Thornton), never above it (1e-12 relative).
  const contact::Material l = law(0.01, 0.3, 0.5);
  const double zero[3] = {0, 0, 0}, v[3] = {1e-3, 0, 0};
  double h[contact::HISTORY_SIZE] = {};
  int touch = 0;
  contact::Result res;
  const jkr::Scales sc = jkr::scales(r / 2.0, l.E, l.gamma);
  const double delta = 0.3 * sc.deltaC, dt = 1e-9;
  bool slid = false;
  for (int step = 0; step < 20000; step++) {
    ASSERT_TRUE((contact::evaluate<contact::normal::JKR, false>(l, pair(delta, v, zero, zero), dt, true, false, touch, h, res)));
    const double ft = std::hypot(res.f[0], res.f[1]);
    const double flim = 0.3 * std::fabs(res.fne + 2.0 * sc.Fc);
    ASSERT_LE(ft, flim * (1.0 + 1e-12)) << "step " << step;
    slid |= ft > flim * (1.0 - 1e-12);
  }
  EXPECT_TRUE(slid);   // the limit was reached
  EXPECT_NEAR(res.f[0] / (0.3 * std::fabs(res.fne + 2.0 * sc.Fc)), -1.0, 1e-12);   // opposes the slip
}

TEST(Contact, NoFrictionNoTangentialForce)
{
  const contact::Material l = law(0.0, 0.0, 0.0);
  const double zero[3] = {0, 0, 0}, v[3] = {0.3, -0.2, -0.1}, w[3] = {1e4, 2e4, 0};
  double h[contact::HISTORY_SIZE] = {};
  int touch = 0;
  contact::Result res;
  ASSERT_TRUE((contact::evaluate<contact::normal::Hertz, false>(l, pair(1e-8, v, w, zero), 1e-9, true, false, touch, h, res)));
  EXPECT_EQ(res.f[0], 0.0);
  EXPECT_EQ(res.f[1], 0.0);
  EXPECT_EQ(res.ti[0] + res.ti[1] + res.ti[2], 0.0);
}

TEST(Contact, RollingTorqueHoldsBelowMcritAndRollsAbove)
{
  // Sphere j fixed, sphere i held in place but free to spin about x under an applied torque M,
  // ramped up over 10 periods of the rolling spring (quasi-static: the spring is undamped,
  // Krijt et al. 2014) and then held. Krijt: k_r = 4 Fc (a/a0)^1.5, xi_crit = a0 (dgamma/gamma)/12;
  // at a = a0, M_crit = pi R a0 dgamma. Below M_crit the contact holds with k_r xi = M (5 %: the
  // ramp leaves a small swing); above it, it rolls: xi stays at xi_crit and i spins up at
  // (M - M_crit)/I (1 %).
  const contact::Material l = law(0.01, 0.0, 0.5);
  const jkr::Scales sc = jkr::scales(r / 2.0, l.E, l.gamma);
  const double xi_crit = sc.a0 * 0.5 / 12.0;
  const double Mcrit = jkr::pi * (r / 2.0) * sc.a0 * 0.5 * l.gamma;
  EXPECT_NEAR(4.0 * sc.Fc * xi_crit / Mcrit, 1.0, 1e-12);
  const double delta = jkr::overlap(sc.a0, r / 2.0, l.E, l.gamma);   // at equilibrium: a = a0
  const double kr = 4.0 * sc.Fc;
  const double period = 2.0 * jkr::pi * std::sqrt(inertia / (kr * r / 2.0));   // I theta'' = -k_r R theta
  const int per = 200, ramp = 10 * per, hold = 4 * per;
  const double dt = period / per;
  for (double ratio : {0.5, 0.9, 1.1, 2.0}) {
    const double M = ratio * Mcrit;
    double h[contact::HISTORY_SIZE] = {}, w[3] = {0, 0, 0};
    const double zero[3] = {0, 0, 0};
    int touch = 0;
    contact::Result res;
    double ximax = 0.0, w_hold = 0.0;
    for (int step = 0; step < ramp + hold; step++) {
      ASSERT_TRUE((contact::evaluate<contact::normal::JKR, false>(l, pair(delta, zero, w, zero), dt, true, false, touch, h, res)));
      const double Mnow = step < ramp ? M * step / ramp : M;
      w[0] += dt * (Mnow + res.ti[0]) / inertia;
      if (step == ramp) w_hold = w[0];
      if (step >= ramp) ximax = std::fmax(ximax, std::hypot(h[contact::H_ROLL], h[contact::H_ROLL + 1]));
    }
    if (ratio < 1.0) {
      EXPECT_LT(ximax, xi_crit) << "M/M_crit = " << ratio;
      EXPECT_NEAR(kr * ximax / M, 1.0, 0.05) << "M/M_crit = " << ratio;
    } else {
      EXPECT_NEAR(ximax / xi_crit, 1.0, 1e-12) << "M/M_crit = " << ratio;
      EXPECT_NEAR((w[0] - w_hold) * inertia / ((M - Mcrit) * (hold - 1) * dt), 1.0, 0.01) << "M/M_crit = " << ratio;
    }
  }
}

TEST(Contact, RollingTorqueIsKrTimesDisplacement)
{
  // A constant relative spin: the torque grows as k_r xi (slope k_r to 1e-9) until xi_crit, then stays.
  const contact::Material l = law(0.01, 0.0, 0.5);
  const jkr::Scales sc = jkr::scales(r / 2.0, l.E, l.gamma);
  const double delta = 2.0 * sc.deltaC;
  const double w[3] = {1e3, 0, 0}, zero[3] = {0, 0, 0};
  double h[contact::HISTORY_SIZE] = {};
  int touch = 0;
  contact::Result res;
  ASSERT_TRUE((contact::evaluate<contact::normal::JKR, false>(l, pair(delta, zero, zero, zero), 1e-9, true, false, touch, h, res)));
  const double a = res.a, kr = 4.0 * sc.Fc * std::pow(a / sc.a0, 1.5), xi_crit = sc.a0 * 0.5 / 12.0;
  for (int step = 1; step < 400; step++) {
    ASSERT_TRUE((contact::evaluate<contact::normal::JKR, false>(l, pair(delta, zero, w, zero), 1e-9, true, false, touch, h, res)));
    const double xi = std::fabs(h[contact::H_ROLL + 1]);
    EXPECT_NEAR(xi, std::fmin(step * 1e-9 * 1e3 * r / 2.0, xi_crit), 1e-9 * xi_crit);
    EXPECT_NEAR(-res.ti[0], kr * xi, 1e-9 * kr * xi_crit);   // opposes the spin of i
    EXPECT_NEAR(res.tj[0], kr * xi, 1e-9 * kr * xi_crit);    // and acts on j the other way
  }
}

TEST(Contact, ReducedStiffnessKeepsTheSeparationWork)
{
  // gamma_mod = gamma (E_mod/E)^(2/5) keeps W = 0.93550 Fc deltaC (Haervig et al. 2017, paper eq. 24).
  const double Rr = 2.5e-6, E = 1e8, g = 0.01;
  for (double f : {1e-1, 1e-3, 1e-5}) {
    const jkr::Scales a = jkr::scales(Rr, E, g);
    const jkr::Scales b = jkr::scales(Rr, f * E, jkrflow::stiffness::reduced_surface_energy(g, f));
    EXPECT_NEAR(b.Fc * b.deltaC / (a.Fc * a.deltaC), 1.0, 1e-12) << "factor " << f;
  }
}
