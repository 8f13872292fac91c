// Unit tests of the M x N routing (cfd-coupler/routing.h) on synthetic decompositions: each
// particle reaches exactly the CFD ranks whose box + margin holds it or a periodic image of it.
#include "jkrflow/coupler/routing.h"

#include <gtest/gtest.h>

#include <random>

using namespace jkrflow::coupler;

namespace {
// n slabs along x of the cube [0, L)^3.
std::vector<Box> slabs(int n, double L)
{
  std::vector<Box> b(n);
  for (int r = 0; r < n; r++) {
    b[r].lo = {r * L / n, 0.0, 0.0};
    b[r].hi = {(r + 1) * L / n, L, L};
  }
  return b;
}
Periodicity periodic_x(double L)
{
  Periodicity p;
  p.periodic = {true, false, false};
  p.length = {L, L, L};
  return p;
}
std::vector<int> ranks(const Router &router, std::array<double, 3> x)
{
  std::vector<Destination> d;
  router.destinations(x.data(), d);
  std::vector<int> r;
  for (auto &e : d) r.push_back(e.rank);
  return r;
}
}  // namespace

TEST(Routing, InteriorParticleGoesToItsRankOnly)
{
  const Router router(slabs(4, 1.0), periodic_x(1.0), 0.01);
  EXPECT_EQ(ranks(router, {0.375, 0.5, 0.5}), std::vector<int>({1}));
}

TEST(Routing, ParticleWithinTheMarginOfABoundaryGoesToBothSides)
{
  const Router router(slabs(4, 1.0), periodic_x(1.0), 0.01);
  EXPECT_EQ(ranks(router, {0.505, 0.5, 0.5}), std::vector<int>({1, 2}));
  EXPECT_EQ(ranks(router, {0.515, 0.5, 0.5}), std::vector<int>({2}));
}

TEST(Routing, PeriodicImageReachesTheRankAcrossTheCyclicPatch)
{
  const Router router(slabs(4, 1.0), periodic_x(1.0), 0.01);
  std::vector<Destination> d;
  const double x[3] = {0.995, 0.5, 0.5};
  router.destinations(x, d);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].rank, 0);               // its image at x - L = -0.005, within the margin of [0, 0.25]
  EXPECT_DOUBLE_EQ(d[0].shift[0], -1.0);
  EXPECT_EQ(d[1].rank, 3);
  EXPECT_DOUBLE_EQ(d[1].shift[0], 0.0);
}

TEST(Routing, NoImagesAlongNonPeriodicDirections)
{
  // Slabs along y, not periodic in y: a particle near y = L is not sent to the rank at y = 0.
  std::vector<Box> b(2);
  b[0].lo = {0, 0, 0};
  b[0].hi = {1, 0.5, 1};
  b[1].lo = {0, 0.5, 0};
  b[1].hi = {1, 1, 1};
  const Router router(b, periodic_x(1.0), 0.01);
  EXPECT_EQ(ranks(router, {0.5, 0.995, 0.5}), std::vector<int>({1}));
}

TEST(Routing, CornerOfATwoByTwoDecompositionReachesFourRanks)
{
  std::vector<Box> b;
  for (int j = 0; j < 2; j++)
    for (int k = 0; k < 2; k++) {
      Box q;
      q.lo = {0.0, 0.5 * j, 0.5 * k};
      q.hi = {1.0, 0.5 * (j + 1), 0.5 * (k + 1)};
      b.push_back(q);
    }
  const Router router(b, periodic_x(1.0), 0.02);
  EXPECT_EQ(ranks(router, {0.3, 0.51, 0.49}), std::vector<int>({0, 1, 2, 3}));
}

TEST(Routing, OutsideEveryBoxIsReported)
{
  const Router router(slabs(2, 1.0), periodic_x(1.0), 0.01);
  const double x[6] = {0.3, 0.5, 0.5, 0.3, 1.2, 0.5};   // the second is beyond y = 1 + margin
  SendPlan plan;
  plan.build(router, x, 2);
  EXPECT_EQ(plan.outside, std::vector<int>({1}));
  EXPECT_EQ(plan.total(), 1);
}

TEST(Routing, RandomDecompositionsSendEveryParticleToItsOwnerAndOnlyToNearRanks)
{
  // Random slab widths along x (periodic) and a 2-way split in z: for random particles, the
  // destinations are exactly the ranks with an image within the margin (brute force), and the
  // plan's records are grouped by rank with matching counts and displacements.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 20; trial++) {
    std::vector<double> cuts = {0.0};
    for (int k = 0; k < 3; k++) cuts.push_back(u(rng));
    cuts.push_back(1.0);
    std::sort(cuts.begin(), cuts.end());
    std::vector<Box> b;
    for (int s = 0; s + 1 < int(cuts.size()); s++)
      for (int h = 0; h < 2; h++) {
        Box q;
        q.lo = {cuts[s], 0.0, 0.5 * h};
        q.hi = {cuts[s + 1], 1.0, 0.5 * (h + 1)};
        b.push_back(q);
      }
    const double margin = 0.03;
    const Router router(b, periodic_x(1.0), margin);
    const int n = 200;
    std::vector<double> x(3 * n);
    for (auto &v : x) v = u(rng);
    SendPlan plan;
    plan.build(router, x.data(), n);
    EXPECT_TRUE(plan.outside.empty());
    int sum = 0;
    for (int r = 0; r < router.ncfd(); r++) {
      EXPECT_EQ(plan.displs[r], sum);
      sum += plan.counts[r];
    }
    EXPECT_EQ(sum, plan.total());
    for (int i = 0; i < n; i++) {
      const double *p = &x[3 * i];
      for (int r = 0; r < router.ncfd(); r++) {
        bool near = false, owner = b[r].contains(p, 0.0);
        for (double s : {-1.0, 0.0, 1.0}) {
          const double y[3] = {p[0] + s, p[1], p[2]};
          near = near || b[r].contains(y, margin);
        }
        int copies = 0;
        for (int k = plan.displs[r]; k < plan.displs[r] + plan.counts[r]; k++) copies += plan.index[k] == i;
        EXPECT_EQ(copies, near ? 1 : 0) << "particle " << i << " rank " << r;
        if (owner) EXPECT_EQ(copies, 1);
      }
    }
  }
}
