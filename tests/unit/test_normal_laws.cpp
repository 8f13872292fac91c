// The normal laws as policies (models/normal_laws.h): the registry, and each law's own numbers
// against closed forms: JKR's characteristic values (Johnson, Kendall & Roberts 1971), DMT's
// pull-off force 4 pi gamma R and equilibrium overlap (Derjaguin, Muller & Toporov 1975), and the
// Hertz limit of both at gamma = 0.
#include "models/contact.h"
#include "models/normal_laws.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace contact = jkrflow::contact;
namespace normal = jkrflow::contact::normal;
namespace jkr = jkrflow::jkr;

namespace {
constexpr double pi = 3.14159265358979323846;
constexpr double r = 5e-6, rho = 2500.0, R = r / 2.0;     // two 10 um spheres
const double m = rho * 4.0 / 3.0 * pi * r * r * r, meff = m / 2.0;

contact::Material material(double gamma, double e = 1.0)
{
  contact::Material mat;
  mat.E = 1e8;
  mat.G = 1e8 / 2.6;
  mat.beta = jkrflow::damping::beta(e);
  mat.gamma = gamma;
  mat.finish();
  return mat;
}

// The normal force of law N at overlap delta (in tension: for a contact formed at delta = 0 first).
template <class N> double force_at(const contact::Material &mat, double delta)
{
  double h[contact::HISTORY_SIZE] = {};
  int touch = 0;
  normal::State s{};
  if (delta < 0.0) N::normal(mat, 0.0, R, true, false, touch, h, s);
  if (!N::normal(mat, delta, R, true, false, touch, h, s)) return NAN;
  return s.fne;
}

// A head-on collision of the two spheres at relative speed v0 with velocity Verlet at step dt, the
// law alone (no tangential part): the relative speed after it, or 0 when they stay together.
template <class N> double collide(const contact::Material &mat, double v0, double dt)
{
  double h[contact::HISTORY_SIZE] = {};
  int touch = 0;
  double delta = -1e-9, v = v0;                              // v = d delta/dt > 0 approaching
  contact::Kinematics k{};
  k.n[2] = 1.0;
  k.R = R;
  k.meff = meff;
  k.ri = k.rj = r;
  auto accel = [&](double d, double vel) {
    k.delta = d;
    k.v[2] = -vel;                                           // v_i - v_j along n: separating > 0
    contact::Result res;
    return contact::evaluate<N, true>(mat, k, dt, true, false, touch, h, res) ? -res.f[2] / meff : 0.0;
  };
  double a = accel(delta, v);
  for (int step = 0; step < 2000000; step++) {
    v += 0.5 * dt * a;
    delta += dt * v;
    a = accel(delta, v);
    v += 0.5 * dt * a;
    if (!touch && delta < -1e-8 && v < 0.0) return -v;
  }
  return 0.0;
}
}  // namespace

TEST(NormalLaws, RegistryFindsEachLawByNameAndRestartId)
{
  EXPECT_EQ(normal::Laws::find("jkr"), 0);
  EXPECT_EQ(normal::Laws::find("hertz"), 1);
  EXPECT_EQ(normal::Laws::find("dmt"), 2);
  EXPECT_EQ(normal::Laws::find("JKR"), -1);
  EXPECT_EQ(normal::Laws::find_id(normal::DMT::id), 2);
  EXPECT_EQ(normal::Laws::find_id(99), -1);
  EXPECT_EQ(normal::Laws::names(), "jkr, hertz or dmt");
  const char *seen = nullptr;
  normal::Laws::visit(2, [&](auto law) { seen = decltype(law)::name; });
  EXPECT_STREQ(seen, "dmt");
}

// dispatch() runs Hertz for a scene without adhesion, whatever the keyword: that holds only if every
// registered law is Hertz at gamma = 0 (force, contact radius, forming and breaking at delta = 0).
TEST(NormalLaws, EveryRegisteredLawIsHertzWithoutAdhesion)
{
  const contact::Material dry = material(0.0);
  for (int i = 0; i < normal::Laws::size; i++) {
    normal::Laws::visit(i, [&](auto law) {
      using N = decltype(law);
      for (double delta : {-1e-9, 0.0, 1e-12, 1e-9, 1e-8, 1e-7}) {
        double hn[contact::HISTORY_SIZE] = {}, hh[contact::HISTORY_SIZE] = {};
        int tn = 0, th = 0;
        normal::State sn{}, sh{};
        const bool on = N::normal(dry, delta, R, true, false, tn, hn, sn);
        const bool oh = normal::Hertz::normal(dry, delta, R, true, false, th, hh, sh);
        ASSERT_EQ(on, oh) << N::name << " at delta " << delta;
        EXPECT_EQ(tn, th) << N::name << " at delta " << delta;
        if (!on) continue;
        EXPECT_EQ(sn.fne, sh.fne) << N::name << " at delta " << delta;
        EXPECT_EQ(sn.a, sh.a) << N::name << " at delta " << delta;
        EXPECT_EQ(sn.a0, 0.0) << N::name << ": no rolling resistance without adhesion";
      }
      EXPECT_EQ(N::extra_cutoff(dry, R), 0.0) << N::name;
      EXPECT_EQ(N::sticking_velocity(dry, R, meff), 0.0) << N::name;
    });
  }
}

// The dispatch the hosts use: the keyword's law with adhesion, Hertz without, damping as asked.
TEST(NormalLaws, DispatchPicksTheLawAndTheDampingOfTheScene)
{
  auto picked = [](int i, bool adhesive, bool damped) {
    std::string out;
    normal::dispatch<normal::Laws>(i, adhesive, damped, [&](auto law, auto d) {
      out = std::string(decltype(law)::name) + (decltype(d)::value ? "+damped" : "");
    });
    return out;
  };
  EXPECT_EQ(picked(normal::Laws::find("dmt"), true, true), "dmt+damped");
  EXPECT_EQ(picked(normal::Laws::find("jkr"), true, false), "jkr");
  EXPECT_EQ(picked(normal::Laws::find("jkr"), false, true), "hertz+damped");
  EXPECT_EQ(picked(normal::Laws::find("dmt"), false, false), "hertz");
}

TEST(NormalLaws, JkrPolicyGivesTheClosedFormScales)
{
  const contact::Material mat = material(0.01);
  const jkr::Scales sc = jkr::scales(R, mat.E, mat.gamma);
  EXPECT_NEAR(normal::JKR::extra_cutoff(mat, R) / sc.deltaC, 1.0, 1e-15);
  EXPECT_NEAR(normal::JKR::pull_off_force(mat, R) / sc.Fc, 1.0, 1e-15);
  // delta(a0) = 1.2114 deltaC (4 digits, JKR theory); F = 0 there
  EXPECT_NEAR(normal::JKR::equilibrium_overlap(mat, R) / sc.deltaC, 1.2114, 1e-4);
  EXPECT_NEAR(jkr::force(jkr::contact_radius(normal::JKR::equilibrium_overlap(mat, R), R, mat.E, mat.gamma), R,
                         mat.E, mat.gamma) / sc.Fc, 0.0, 1e-9);
  // W = 0.93550 Fc deltaC and v_s = 0.07092 m/s for this pair (the values of test_jkr_contact.cpp)
  EXPECT_NEAR(jkr::separation_work(sc.Fc, sc.deltaC) / (sc.Fc * sc.deltaC), 0.93550, 1e-5);
  EXPECT_NEAR(normal::JKR::sticking_velocity(mat, R, meff), 0.07092, 1e-5);
  // gamma = 0: nothing of the adhesion is left
  const contact::Material dry = material(0.0);
  EXPECT_EQ(normal::JKR::extra_cutoff(dry, R), 0.0);
  EXPECT_EQ(normal::JKR::sticking_velocity(dry, R, meff), 0.0);
  EXPECT_EQ(force_at<normal::JKR>(dry, 1e-8), force_at<normal::Hertz>(dry, 1e-8));
}

TEST(NormalLaws, DmtForceIsHertzLessTheConstantPullOff)
{
  const contact::Material mat = material(0.01);
  const double Fpo = 4.0 * pi * mat.gamma * R;               // 2 pi w R, w = 2 gamma
  EXPECT_NEAR(normal::DMT::pull_off_force(mat, R) / Fpo, 1.0, 1e-15);
  for (double delta : {1e-12, 1e-9, 1e-8, 1e-7}) {
    const double hertz = 4.0 / 3.0 * mat.E * std::sqrt(R) * std::pow(delta, 1.5);
    EXPECT_NEAR(force_at<normal::DMT>(mat, delta), hertz - Fpo, 1e-12 * Fpo) << delta;
  }
  // (4/3) E sqrt(R) delta^(3/2) = Fpo at delta = (3 pi gamma sqrt(R)/E)^(2/3)
  const double deq = std::pow(3.0 * pi * mat.gamma * std::sqrt(R) / mat.E, 2.0 / 3.0);
  EXPECT_NEAR(normal::DMT::equilibrium_overlap(mat, R) / deq, 1.0, 1e-12);
  EXPECT_NEAR(force_at<normal::DMT>(mat, deq) / Fpo, 0.0, 1e-12);
  // the stiffness there, against a central difference of the force
  const double h = 1e-4 * deq;
  const double dFdd = (force_at<normal::DMT>(mat, deq + h) - force_at<normal::DMT>(mat, deq - h)) / (2.0 * h);
  EXPECT_NEAR(normal::DMT::equilibrium_stiffness(mat, R) / dFdd, 1.0, 1e-6);
  EXPECT_EQ(normal::DMT::extra_cutoff(mat, R), 0.0);
  // gamma = 0: exactly Hertz
  const contact::Material dry = material(0.0);
  EXPECT_EQ(force_at<normal::DMT>(dry, 1e-8), force_at<normal::Hertz>(dry, 1e-8));
}

TEST(NormalLaws, DmtContactLetsGoAtContactAndHasNoRollingResistance)
{
  contact::Material mat = material(0.01);
  mat.hysteresis = 0.5;
  double h[contact::HISTORY_SIZE] = {};
  int touch = 0;
  contact::Kinematics k{};
  k.n[2] = 1.0;
  k.R = R;
  k.meff = meff;
  k.ri = k.rj = r;
  k.wdiff[0] = 1e3;                                          // rolling
  contact::Result res;
  k.delta = 1e-9;
  ASSERT_TRUE((contact::evaluate<normal::DMT, false>(mat, k, 1e-9, true, false, touch, h, res)));
  EXPECT_EQ(touch, 1);
  normal::State s{};
  int t2 = 1;
  double h2[contact::HISTORY_SIZE] = {};
  ASSERT_TRUE(normal::DMT::normal(mat, 1e-9, R, false, false, t2, h2, s));
  EXPECT_EQ(s.a0, 0.0);                                     // gives no rolling scale
  EXPECT_EQ(s.roll, 0.0);
  for (int c = 0; c < 3; c++) EXPECT_EQ(res.ti[c], 0.0);   // no friction (mu = 0), no rolling torque
  k.delta = -1e-12;                                          // apart: no hold in tension
  EXPECT_FALSE((contact::evaluate<normal::DMT, false>(mat, k, 1e-9, true, false, touch, h, res)));
  EXPECT_EQ(touch, 0);
}

TEST(NormalLaws, UndampedDmtCollisionIsElasticAndDampingMakesItStick)
{
  // The DMT force depends on the overlap alone (the same on approach and separation), so an
  // undamped collision gives back all its energy: e = 1 at any speed, within the integration error.
  // That error comes from the force's jump by Fpo as the contact forms and breaks: a step that
  // straddles it misplaces up to Fpo v0 dt of work, so |e - 1| stays below 2 Fpo dt/(m* v0) (plus
  // the smooth part's, below 1e-4 here).
  const contact::Material mat = material(0.01);
  const double dt = 1e-10, Fpo = normal::DMT::pull_off_force(mat, R);
  for (double v0 : {0.02, 0.2, 2.0})
    EXPECT_NEAR(collide<normal::DMT>(mat, v0, dt) / v0, 1.0, 2.0 * Fpo * dt / (meff * v0) + 1e-4) << v0;
  // With damping (e = 0.3) a slow pair stays together, a fast one rebounds.
  const contact::Material damped = material(0.01, 0.3);
  EXPECT_EQ(collide<normal::DMT>(damped, 0.01, dt), 0.0);
  EXPECT_GT(collide<normal::DMT>(damped, 2.0, dt), 0.0);
  EXPECT_EQ(normal::DMT::sticking_velocity(mat, R, meff), 0.0);
}
