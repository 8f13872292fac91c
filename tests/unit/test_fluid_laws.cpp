// The fluid-force laws of models/drag.h, models/lift.h, models/fluid_field.h and their entry point models/fluid_force.h against published
// values and limits (Benyahia-Syamlal-O'Brien, Schiller-Naumann, Loth-Dorgan, Dennis, Reichardt, Blasius).
#include "models/drag.h"
#include "models/drag_integration.h"
#include "models/fluid_field.h"
#include "models/fluid_force.h"
#include "models/lift.h"

#include <gtest/gtest.h>

#include <cmath>

namespace drag = jkrflow::drag;
namespace lift = jkrflow::lift;
namespace field = jkrflow::field;

TEST(Drag, BsoReproducesTheReferenceTable)
{
  // F(phi, Re) of Benyahia, Syamlal & O'Brien (2006), 4 decimals: to 1e-4.
  const double Re[6] = {0.0, 0.1, 1.0, 5.0, 10.0, 50.0};
  const double phi[4] = {0.001, 0.01, 0.1, 0.3};
  const double F[4][6] = {{1.0000, 1.0375, 1.1073, 1.2577, 1.4457, 2.9499},
                          {1.0000, 1.0375, 1.3326, 1.5166, 1.7467, 3.5876},
                          {2.9241, 2.9252, 3.0359, 3.6949, 4.3339, 9.4455},
                          {9.8500, 9.8513, 9.9766, 12.0533, 13.3979, 24.1554}};
  for (int i = 0; i < 4; i++)
    for (int k = 0; k < 6; k++)
      EXPECT_NEAR(drag::bso(phi[i], Re[k]), F[i][k], 1e-4) << "phi " << phi[i] << " Re " << Re[k];
}

TEST(Drag, StokesLimits)
{
  // F -> 1 as phi, Re -> 0 (Stokes): BSO and Schiller-Naumann to 1e-6 at Re = 1e-8.
  EXPECT_NEAR(drag::bso(0.0, 1e-8), 1.0, 1e-6);
  EXPECT_NEAR(drag::bso(1e-9, 1e-8), 1.0, 1e-6);
  EXPECT_NEAR(drag::schiller_naumann(1e-8), 1.0, 1e-6);
  EXPECT_EQ(drag::stokes(), 1.0);
  // Schiller-Naumann's Newton regime: C_D = 0.44 above Re ~ 1000, F = 0.44 Re / 24.
  EXPECT_NEAR(drag::schiller_naumann(1e4), 0.44e4 / 24.0, 1e-9);
}

TEST(Drag, BsoIsContinuousInRe)
{
  // The branches meet at Re_T1 / Re_T2 (by construction of the fit): jumps below 1e-9.
  for (double phi : {0.005, 0.01, 0.05, 0.1, 0.2, 0.3, 0.45}) {
    const drag::BSO c = drag::bso_coefficients(phi);
    const double ReT = c.Re_switch;   // Re_T1 (dilute) or Re_T2
    EXPECT_NEAR(drag::bso(c, ReT * (1 + 1e-12)), drag::bso(c, ReT * (1 - 1e-12)), 1e-9) << "phi " << phi;
  }
}

TEST(DragIntegration, RelaxationFactorIsTheExactStepOfLinearRelaxation)
{
  // phi(h) = (1 - e^{-h})/h: a kick of dt phi F/m from slip w leaves w e^{-h} (F = k w, h = dt k/m).
  for (double h : {1e-12, 1e-6, 0.01, 1.0, 2.0, 10.0, 1e3}) {
    const double after = 1.0 - h * drag::relaxation_factor(h);   // slip 1, one kick
    EXPECT_NEAR(after, std::exp(-h), 1e-15 + 1e-13 * std::exp(-h)) << h;
  }
  EXPECT_EQ(drag::relaxation_factor(0.0), 1.0);                  // no drag: Verlet's own kick
  EXPECT_NEAR(drag::relaxation_factor(1e-300), 1.0, 1e-15);      // no 0/0 near zero
  EXPECT_NEAR(drag::relaxation_factor(1e6), 1e-6, 1e-21);        // 1/h for h >> 1
  EXPECT_TRUE(std::isfinite(drag::relaxation_factor(1e308)));
}

TEST(DragIntegration, ExponentialForceKeepsTheTotalKickAndTheFixedPoint)
{
  // The fluid force (from the law's F_f and the total F_f + F_n) is what makes the total kick
  // phi (F_f + F_n): with F_n = -F_f (terminal velocity, total 0) it is F_f, the drag that
  // balances; with F_n = 0 it is phi F_f; phi = 1 returns F_f exactly.
  const double phi = drag::relaxation_factor(10.0);
  EXPECT_DOUBLE_EQ(drag::exponential_fluid_force(phi, 3.0, 3.0), phi * 3.0);
  EXPECT_EQ(drag::exponential_fluid_force(phi, 3.0, 0.0), 3.0);
  EXPECT_DOUBLE_EQ(drag::exponential_fluid_force(phi, 2.0, 7.0) + 5.0, phi * 7.0);
  EXPECT_EQ(drag::exponential_fluid_force(1.0, 2.0, 1e300), 2.0);
}

TEST(Lift, SaffmanWithJStarOne)
{
  // With J* = 1 (eps > 20 is within 1e-3 of it; evaluate the Saffman part directly): |F| =
  // 1.615 mu d |w| sqrt(|omega| d^2/nu) (Saffman 1965), 1e-12 relative, along w x omega (the
  // faster fluid side for a lagging particle in u_x = G y).
  const double d = 1e-5, rho = 1.2, nu = 1.5e-5, mu = rho * nu;
  const double w[3] = {0.01, 0.0, 0.0}, om[3] = {0.0, 0.0, -200.0};
  double F[3];
  lift::shear(w, om, d, rho, nu, F);
  const double eps = std::sqrt(nu * 200.0) / 0.01;
  const double saffman = 1.615 * mu * d * 0.01 * std::sqrt(200.0 * d * d / nu);
  EXPECT_NEAR(F[1] / (lift::J_star(eps) * saffman), 12.92 / 8.0 / 1.615, 1e-12);   // 1.615 = 12.92/8 (3 digits)
  EXPECT_NEAR(12.92 / 8.0, 1.615, 1e-12);
  EXPECT_GT(F[1] * lift::J_star(eps), 0.0);
  EXPECT_EQ(F[0], 0.0);
  EXPECT_EQ(F[2], 0.0);
}

TEST(Lift, JStarMiddleBranchIsMeisFitAsPrinted)
{
  // Mei (1992) as Loth & Dorgan (2009) print it: J* = 0.3{1 + tanh[2.5(log10 eps + 0.191)]}
  // {2/3 + tanh[6 eps - 1.92]}, evaluated here with std::tanh and std::log10 (the law rewrites it
  // through exp; a rounded e^(-0.955) there showed as a 1e-4 error at eps = 0.1).
  for (double e : {0.1, 0.15, 0.3, 1.0, 3.0, 10.0, 20.0}) {
    const double mei = 0.3 * (1.0 + std::tanh(2.5 * (std::log10(e) + 0.191))) * (2.0 / 3.0 + std::tanh(6.0 * e - 1.92));
    EXPECT_NEAR(lift::J_star(e), mei, 1e-12 * std::fabs(mei)) << "eps " << e;
  }
}

TEST(Lift, JStarBranchesAreContinuous)
{
  // The three pieces of J*(eps) meet at eps = 0.1 and 20 to 1 % of the Saffman value (J* = 1).
  for (double e : {0.1, 20.0})
    EXPECT_NEAR(lift::J_star(e * (1 - 1e-9)), lift::J_star(e * (1 + 1e-9)), 0.01) << "eps " << e;
  EXPECT_NEAR(lift::J_star(1e3), 1.0, 1e-6);
}

TEST(Lift, RotationalLiftIsRubinowKellerAtLowRe)
{
  // Re_p -> 0: F = pi r^3 rho (Omega x w) (Rubinow & Keller 1961); the correction goes as
  // 0.18 sqrt(Re_p): 1e-7 relative at Re_p = 1e-15.
  const double d = 1e-5, rho = 1000.0, nu = 1e-6;
  const double w[3] = {1e-16, 0.0, 0.0}, Om[3] = {0.0, 0.0, 50.0};
  double F[3];
  lift::rotation(w, Om, d, rho, nu, F);
  const double rk = lift::pi * std::pow(d / 2, 3) * rho * (50.0 * 1e-16);   // (Omega x w)_y = Om_z w_x
  EXPECT_NEAR(F[1] / rk, 1.0, 1e-7);
}

TEST(Lift, TorqueIsStokesBelow32AndContinuousThere)
{
  // T = -8 pi mu r^3 (omega_p - omega_f/2) for Re_r <= 32 (exact), and the Dennis correction meets
  // it at Re_r = 32 to 0.2 % (its fit constants carry 3 digits).
  const double d = 1e-4, mu = 1e-3, nu = 1e-6;
  const double Om[3] = {0.0, -30.0, 0.0};
  double T[3];
  lift::torque(Om, d, mu, nu, T);
  EXPECT_NEAR(T[1] / (8.0 * lift::pi * mu * std::pow(d / 2, 3) * -30.0), 1.0, 1e-14);
  EXPECT_NEAR(lift::torque_factor(32.0 * (1 + 1e-12)), 1.0, 2e-3);
  EXPECT_EQ(lift::torque_factor(31.9), 1.0);
}

TEST(Lift, EveryTermVanishesSmoothlyAtZero)
{
  // Exactly zero and 1e-300 slip, vorticity or relative spin: finite and -> 0 (no NaN).
  const double d = 1e-5, rho = 1.2, nu = 1.5e-5, mu = rho * nu;
  for (double tiny : {0.0, 1e-300}) {
    const double w[3] = {tiny, 0.0, 0.0}, om[3] = {0.0, 0.0, 100.0};
    const double w1[3] = {0.1, 0.0, 0.0}, om0[3] = {0.0, 0.0, tiny};
    double F[3], T[3];
    for (auto *pair : {&w, &w1}) {
      for (auto *o : {&om, &om0}) {
        lift::shear(*pair, *o, d, rho, nu, F);
        for (double v : F) { EXPECT_TRUE(std::isfinite(v)); EXPECT_LT(std::fabs(v), 1e-12); }
        lift::rotation(*pair, *o, d, rho, nu, F);
        for (double v : F) { EXPECT_TRUE(std::isfinite(v)); EXPECT_LT(std::fabs(v), 1e-12); }
      }
    }
    lift::torque(om0, d, mu, nu, T);
    for (double v : T) { EXPECT_TRUE(std::isfinite(v)); EXPECT_LT(std::fabs(v), 1e-300); }
  }
}

TEST(Lift, KeptCoefficientsHoldWithinTheirToleranceOnly)
{
  // Never-computed coefficients do not hold; at tol 0 only equal values; each squared magnitude
  // within tol (relative), the same diameter and J* branch otherwise; a NaN never holds. A term
  // switched off leaves its magnitude out of the window.
  const double nu = 1.5e-5, rho = 1.2, mu = rho * nu, d = 1e-5;
  lift::Coefficients never;
  EXPECT_FALSE(lift::holds(never, 0.0, 0.0, 0.0, d, nu));
  // |w|^2 = 4, |omega_f|^2 = 9, |Omega|^2 = 1: eps = sqrt(3 nu)/2, far from 0.1.
  const lift::Coefficients exact = lift::coefficients(4.0, 9.0, 1.0, d, rho, mu, nu, 0.0, true, true, true);
  EXPECT_TRUE(lift::holds(exact, 4.0, 9.0, 1.0, d, nu));
  EXPECT_FALSE(lift::holds(exact, 4.0 * (1 + 1e-15), 9.0, 1.0, d, nu));
  EXPECT_FALSE(lift::holds(exact, 4.0, 9.0, 1.0 * (1 - 1e-15), d, nu));
  const lift::Coefficients c = lift::coefficients(4.0, 9.0, 1.0, d, rho, mu, nu, 0.01, true, true, true);
  EXPECT_EQ(c.shear, lift::shear_coefficient(2.0, 3.0, d, rho, nu));
  EXPECT_EQ(c.rotation, lift::rotation_coefficient(2.0, 1.0, d, rho, nu));
  EXPECT_EQ(c.torque, lift::torque_coefficient(1.0, d, mu, nu));
  EXPECT_TRUE(lift::holds(c, 4.0 * 1.0099, 9.0 * 0.9901, 1.0 * 1.0099, d, nu));
  EXPECT_FALSE(lift::holds(c, 4.0 * 1.0101, 9.0, 1.0, d, nu));
  EXPECT_FALSE(lift::holds(c, 4.0 * 0.9899, 9.0, 1.0, d, nu));
  EXPECT_FALSE(lift::holds(c, 4.0, 9.0 * 0.9899, 1.0, d, nu));
  EXPECT_FALSE(lift::holds(c, 4.0, 9.0, 1.0101, d, nu));
  EXPECT_FALSE(lift::holds(c, 4.0, 9.0, 1.0, 1.1 * d, nu));
  EXPECT_FALSE(lift::holds(c, NAN, 9.0, 1.0, d, nu));
  EXPECT_FALSE(lift::holds(c, 4.0, 9.0, NAN, d, nu));
  // Shear lift off: |omega_f| does not matter; rotation and torque off: |Omega| does not.
  const lift::Coefficients spin = lift::coefficients(4.0, 9.0, 1.0, d, rho, mu, nu, 0.01, false, true, true);
  EXPECT_EQ(spin.shear, 0.0);
  EXPECT_TRUE(lift::holds(spin, 4.0, 1e6, 1.0, d, nu));
  EXPECT_FALSE(lift::holds(spin, 4.0, 9.0, 2.0, d, nu));
  const lift::Coefficients shear = lift::coefficients(4.0, 9.0, 1.0, d, rho, mu, nu, 0.01, true, false, false);
  EXPECT_EQ(shear.rotation, 0.0);
  EXPECT_EQ(shear.torque, 0.0);
  EXPECT_TRUE(lift::holds(shear, 4.0, 9.0, 1e6, d, nu));
  EXPECT_FALSE(lift::holds(shear, 4.0, 18.0, 1.0, d, nu));
  // The torque alone does not depend on |w|.
  const lift::Coefficients torque = lift::coefficients(4.0, 9.0, 1.0, d, rho, mu, nu, 0.01, false, false, true);
  EXPECT_TRUE(lift::holds(torque, 400.0, 9.0, 1.0, d, nu));
  EXPECT_FALSE(lift::holds(torque, 4.0, 9.0, 2.0, d, nu));
  // Near eps = 0.1 the branch is checked too: |w|^2 = 4, eps = sqrt(nu |omega_f|)/|w| = 0.1 at
  // |omega_f| = 0.04/nu (below the Re cap for d = 1e-5).
  const double below = std::pow(0.04 / nu * 0.999, 2), above = std::pow(0.04 / nu * 1.001, 2);
  const lift::Coefficients j = lift::coefficients(4.0, below, 1.0, d, rho, mu, nu, 0.01, true, true, true);
  EXPECT_EQ(j.low, 1.0);
  EXPECT_EQ(j.near_jump, 1.0);
  EXPECT_TRUE(lift::holds(j, 4.0, below, 1.0, d, nu));
  EXPECT_FALSE(lift::holds(j, 4.0, above, 1.0, d, nu));   // crossed it
  lift::Coefficients far = j;
  far.near_jump = 0.0;
  EXPECT_TRUE(lift::holds(far, 4.0, above, 1.0, d, nu));  // not looked at
  EXPECT_EQ(lift::near_jump(0.1 * (1 + 0.019), 0.01), 1.0);
  EXPECT_EQ(lift::near_jump(0.1 * (1 - 0.021), 0.01), 0.0);
}

TEST(Lift, LowBranchIsEpsBelowOneTenthOnBothSidesOfTheReCap)
{
  // low_branch(w2, om2, d, nu) against eps computed as shear_coefficient does (with and without
  // the Re_p cap at 50).
  const double d = 2e-5, nu = 1.5e-5;
  for (double wm : {1e-3, 0.1, 10.0, 30.0, 37.4, 37.6, 60.0, 500.0}) {
    for (double om : {1.0, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7}) {
      const double Re = d * wm / nu;
      const double eps = Re < lift::Re_max ? std::sqrt(nu * om) / wm : std::sqrt(om * d / (wm * lift::Re_max));
      if (std::fabs(eps - 0.1) < 1e-9) continue;
      EXPECT_EQ(lift::low_branch(wm * wm, om * om, d, nu), eps < 0.1 ? 1.0 : 0.0) << wm << " " << om;
    }
  }
}

TEST(Lift, ForcesAreTheirCoefficientsTimesTheCrossProducts)
{
  // The fix applies c_s (w x omega_f), c_r (Omega x w), c_t Omega with kept coefficients: the same
  // numbers as the force functions of the fits (to round-off) across the J* branches and the Re cap.
  const double d = 2e-5, rho = 1.2, nu = 1.5e-5, mu = rho * nu;
  for (double wm : {1e-3, 0.05, 0.3, 2.0, 60.0}) {
    const double w[3] = {0.6 * wm, -0.8 * wm, 0.0}, om[3] = {300.0, 1000.0, -2000.0}, Om[3] = {-4e4, 1e3, 2e5};
    const double omm = lift::norm(om), Omm = lift::norm(Om);
    double F[3], R[3], T[3];
    lift::shear(w, om, d, rho, nu, F);
    lift::rotation(w, Om, d, rho, nu, R);
    lift::torque(Om, d, mu, nu, T);
    const double cs = lift::shear_coefficient(wm, omm, d, rho, nu);
    const double cr = lift::rotation_coefficient(wm, Omm, d, rho, nu);
    const double ct = lift::torque_coefficient(Omm, d, mu, nu);
    const double ws[3] = {w[1] * om[2] - w[2] * om[1], w[2] * om[0] - w[0] * om[2], w[0] * om[1] - w[1] * om[0]};
    const double wr[3] = {Om[1] * w[2] - Om[2] * w[1], Om[2] * w[0] - Om[0] * w[2], Om[0] * w[1] - Om[1] * w[0]};
    for (int c = 0; c < 3; c++) {
      EXPECT_NEAR(F[c], cs * ws[c], 1e-12 * lift::norm(F)) << "|w| " << wm;
      EXPECT_NEAR(R[c], cr * wr[c], 1e-12 * lift::norm(R)) << "|w| " << wm;
      EXPECT_NEAR(T[c], ct * Om[c], 1e-12 * lift::norm(T)) << "|w| " << wm;
    }
  }
}

TEST(Field, PipeProfilesAndVorticity)
{
  // Poiseuille: u = 2 Ub (1 - r^2/R^2), curl u by central differences (1e-6); Reichardt: U+ = y+
  // at the wall (1e-3 at y+ = 0.01) and ln(y+)/0.41 + 5.2 at y+ = 100 (1 %) and 1000 (0.1 %); Blasius at Re = 1e4:
  // u_tau/Ub = 0.0629 (Blasius at Re = 10^4: 0.063).
  field::Field f;
  f.kind = field::Kind::poiseuille;
  f.Ub = 2.0;
  f.R = 0.01;
  const double x[3] = {0.3, 0.004, -0.002};
  double u[3], om[3];
  field::sample(f, x, u, om);
  EXPECT_NEAR(u[0], 4.0 * (1.0 - 2e-5 / 1e-4), 1e-12);
  const double h = 1e-7;
  double up[3], um[3], o2[3];
  const double xp[3] = {x[0], x[1], x[2] + h}, xm[3] = {x[0], x[1], x[2] - h};
  field::sample(f, xp, up, o2);
  field::sample(f, xm, um, o2);
  EXPECT_NEAR(om[1], (up[0] - um[0]) / (2 * h), 1e-6 * std::fabs(om[1]));
  EXPECT_NEAR(field::reichardt(0.01) / 0.01, 1.0, 1e-3);
  EXPECT_NEAR(field::reichardt(100.0) / (std::log(100.0) / 0.41 + 5.2), 1.0, 0.01);
  EXPECT_NEAR(field::reichardt(1000.0) / (std::log(1000.0) / 0.41 + 5.2), 1.0, 0.001);
  EXPECT_NEAR(field::blasius_friction_velocity(1.0, 0.1, 1e-5), 0.0629, 1e-4);
  const double d = 1e-3;
  EXPECT_NEAR((field::reichardt(30 + d) - field::reichardt(30 - d)) / (2 * d), field::reichardt_slope(30), 1e-8);
}

// --- the entry point (models/fluid_force.h)

namespace {
namespace fluid = jkrflow::fluid;
fluid::Fluid air(bool lift_on)
{
  fluid::Fluid fl(1.2, 1.8e-5);
  fl.shear = fl.rotation = fl.torque = lift_on;
  return fl;
}
// A sample of velocity (ux, 0, 0) and vorticity (0, 0, wz).
fluid::Sample sample(double ux, double wz, double alpha)
{
  return fluid::Sample{{ux, 0.0, 0.0}, {0.0, 0.0, wz}, alpha};
}
}  // namespace

TEST(FluidForce, StokesDragAndTheReynoldsNumber)
{
  const fluid::Fluid fl = air(false);
  const double d = 2e-5, v[3] = {0.1, -0.2, 0.05}, wp[3] = {0, 0, 0};
  fluid::Kept kept;
  fluid::Result r;
  double F[3], T[3];
  fluid::force<fluid::Drag::stokes, false>(fl, sample(1.0, 0.0, 1.0), d, v, wp, nullptr, kept, F, T, r);
  const double w[3] = {0.9, 0.2, -0.05};
  for (int c = 0; c < 3; c++) EXPECT_NEAR(F[c], 3.0 * jkrflow::lift::pi * fl.mu * d * w[c], 1e-12 * std::fabs(F[0]));
  EXPECT_NEAR(r.Re_p, d * std::sqrt(0.81 + 0.04 + 0.0025) / fl.nu, 1e-12);
  for (int c = 0; c < 3; c++) EXPECT_EQ(T[c], 0.0);
}

TEST(FluidForce, TableResponseTimeFactorsAreTheLawsAtZeroSlip)
{
  // k(w -> 0)/(3 pi mu d) of each law against the table's factor, and the BSO factors against the
  // published Re = 0 column (Benyahia et al. 2006): F(0.1, 0) = 2.9241, F(0.3, 0) = 9.8500.
  const fluid::Fluid fl = air(false);
  const double d = 2e-5, v[3] = {0, 0, 0}, wp[3] = {0, 0, 0}, stokes = 3.0 * jkrflow::lift::pi * fl.mu * d;
  for (double alpha : {1.0, 0.995, 0.9, 0.7}) {
    fluid::Kept kept;   // unset: the first call computes the coefficients of its alpha_f
    fluid::Result r;
    double F[3], T[3];
    fluid::force<fluid::Drag::bso, false>(fl, sample(1e-9, 0.0, alpha), d, v, wp, nullptr, kept, F, T, r);
    EXPECT_NEAR(r.k / stokes, fluid::drag_law(fluid::Drag::bso).zero_slip_factor(alpha), 1e-6) << alpha;
    fluid::force<fluid::Drag::schiller_naumann, false>(fl, sample(1e-9, 0.0, alpha), d, v, wp, nullptr, kept, F, T, r);
    EXPECT_NEAR(r.k / stokes, fluid::drag_law(fluid::Drag::schiller_naumann).zero_slip_factor(alpha), 1e-6);
  }
  EXPECT_NEAR(fluid::bso_factor(0.9), 0.81 * 2.9241, 0.81 * 1e-4);
  EXPECT_NEAR(fluid::bso_factor(0.7), 0.49 * 9.8500, 0.49 * 1e-4);
  EXPECT_EQ(fluid::drag_law(fluid::Drag::none).zero_slip_factor(1.0), 0.0);
  EXPECT_EQ(fluid::find_drag_law("schiller_naumann")->kind, fluid::Drag::schiller_naumann);
  EXPECT_EQ(fluid::find_drag_law("Stokes"), nullptr);
  EXPECT_EQ(fluid::drag_law_names(), "bso, schiller_naumann, stokes, none");
}

TEST(FluidForce, LiftAndTorqueAreTheSumOfTheSeparateLaws)
{
  // With coeff_tol 0 the entry point's lift and torque are lift.h's shear(), rotation() and
  // torque() of the same slip, vorticity and relative spin (to round-off).
  const fluid::Fluid fl = air(true);
  const double d = 2e-5, v[3] = {0.3, 0.1, 0.0}, wp[3] = {10.0, -50.0, 300.0};
  const fluid::Sample s{{1.0, 0.2, -0.1}, {40.0, 20.0, 2000.0}, 1.0};
  fluid::Kept kept;
  fluid::Result r;
  double F[3], T[3];
  fluid::force<fluid::Drag::none, true>(fl, s, d, v, wp, nullptr, kept, F, T, r);
  EXPECT_TRUE(r.refreshed);
  const double w[3] = {0.7, 0.1, -0.1};
  double Om[3];
  for (int c = 0; c < 3; c++) Om[c] = 0.5 * s.omega[c] - wp[c];
  double Fs[3], Fr[3], Ts[3];
  jkrflow::lift::shear(w, s.omega, d, fl.rho, fl.nu, Fs);
  jkrflow::lift::rotation(w, Om, d, fl.rho, fl.nu, Fr);
  jkrflow::lift::torque(Om, d, fl.mu, fl.nu, Ts);
  for (int c = 0; c < 3; c++) {
    EXPECT_NEAR(F[c], Fs[c] + Fr[c], 1e-12 * (std::fabs(Fs[c]) + std::fabs(Fr[c]) + 1e-30)) << c;
    EXPECT_NEAR(T[c], Ts[c], 1e-12 * std::fabs(Ts[c]) + 1e-30) << c;
  }
  fluid::force<fluid::Drag::none, true>(fl, s, d, v, wp, nullptr, kept, F, T, r);
  EXPECT_FALSE(r.refreshed);   // the same state: the kept coefficients serve
}

TEST(FluidForce, BuoyancyIsTheDisplacedFluidsWeight)
{
  fluid::Fluid fl(1000.0, 1e-3);   // water; no lift or torque
  fl.shear = fl.rotation = fl.torque = false;
  fl.buoyancy = true;
  fl.g[2] = -9.81;
  const double d = 1e-4, v[3] = {0, 0, 0}, wp[3] = {0, 0, 0};
  fluid::Kept kept;
  fluid::Result r;
  double F[3], T[3];
  fluid::force<fluid::Drag::none, false>(fl, sample(0.0, 0.0, 1.0), d, v, wp, nullptr, kept, F, T, r);
  EXPECT_NEAR(F[2], 1000.0 * jkrflow::lift::pi / 6.0 * d * d * d * 9.81, 1e-15);
  EXPECT_EQ(F[0], 0.0);
}
