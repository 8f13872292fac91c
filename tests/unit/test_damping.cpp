// The damping law of models/damping.h in its limits (paper eqs. 14-16; Tsuji et al. 1992 form).
// The restitution it produces in a collision is checked in tests/lammps (Hertz path: e out = e in).
#include "models/damping.h"

#include <gtest/gtest.h>

#include <cmath>

namespace damping = jkrflow::damping;

TEST(Damping, BetaLimits)
{
  EXPECT_EQ(damping::beta(1.0), 0.0);                 // e = 1: no damping, exactly
  // e -> 0: beta -> -1 + pi^2/(2 ln^2 e) (next term O(ln^-4 e), here 1.6e-10).
  const double L = std::log(1e-300), pi = 3.14159265358979323846;
  EXPECT_NEAR(damping::beta(1e-300), -1.0 + pi * pi / (2.0 * L * L), 1e-9);
  // beta(e) is monotone in e and negative below 1.
  double prev = -1.0;
  for (double e = 0.05; e < 1.0; e += 0.05) {
    const double b = damping::beta(e);
    EXPECT_LT(b, 0.0);
    EXPECT_GT(b, prev);
    prev = b;
  }
}

TEST(Damping, CoefficientIsNonNegativeAndScalesAsSqrtStiffnessMass)
{
  const double b = damping::beta(0.5);
  const double eta = damping::coefficient(b, 2.0e3, 1.0e-12);
  EXPECT_GT(eta, 0.0);
  EXPECT_NEAR(damping::coefficient(b, 8.0e3, 1.0e-12) / eta, 2.0, 1e-14);
  EXPECT_NEAR(damping::coefficient(b, 2.0e3, 4.0e-12) / eta, 2.0, 1e-14);
  EXPECT_EQ(damping::coefficient(0.0, 2.0e3, 1.0e-12), 0.0);
}
