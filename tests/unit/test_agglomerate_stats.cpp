// Unit tests of models/agglomerate_stats.h: the paper's agglomerate statistics from sizes and
// radial positions (values by hand from the definitions in Haervig et al. 2018 §3.5-3.9).
#include "models/agglomerate_stats.h"

#include <gtest/gtest.h>

using namespace jkrflow::agglomerate;

TEST(AgglomerateStats, SummaryOfKnownSizes)
{
  // 10 particles: agglomerates of 2, 3 and 2; 3 singles.
  const Summary s = summarise({2, 3, 2}, 10);
  EXPECT_EQ(s.n_agglomerates, 3);
  EXPECT_DOUBLE_EQ(s.fraction, 0.7);
  EXPECT_DOUBLE_EQ(s.mean_size, 7.0 / 3.0);
  EXPECT_EQ(s.max_size, 3);
}

TEST(AgglomerateStats, NoAgglomeratesIsZeroNotNaN)
{
  const Summary s = summarise({}, 5);
  EXPECT_EQ(s.n_agglomerates, 0);
  EXPECT_EQ(s.fraction, 0);
  EXPECT_EQ(s.mean_size, 0);
  EXPECT_EQ(s.max_size, 1);
  EXPECT_EQ(summarise({}, 0).max_size, 0);
}

TEST(AgglomerateStats, HistogramCountsSinglesAndCapsTheLastBin)
{
  const auto h = size_histogram({2, 3, 2, 7, 12}, 30, 5);
  ASSERT_EQ(h.size(), 5u);
  EXPECT_EQ(h[0], 30 - 26);   // singles
  EXPECT_EQ(h[1], 2);
  EXPECT_EQ(h[2], 1);
  EXPECT_EQ(h[3], 0);
  EXPECT_EQ(h[4], 2);         // 7 and 12: sizes >= 5
}

TEST(AgglomerateStats, UniformAreaDensityIsOneInBothNormalisations)
{
  // Counts proportional to the annulus areas (2k+1): a uniform density, C_r/C = 1 everywhere.
  std::vector<double> counts;
  for (int k = 0; k < 10; k++) counts.push_back(3.0 * (2 * k + 1));
  for (bool by_volume : {false, true})
    for (double v : normalised_density(counts, by_volume)) EXPECT_NEAR(v, 1.0, 1e-14);
}

TEST(AgglomerateStats, NormalisationsDifferAsDefined)
{
  // Two sections, one point in each: densities 1/1 and 1/3 (areas 1 and 3).
  const auto sec = normalised_density({1, 1}, false);   // mean density 2/3
  EXPECT_DOUBLE_EQ(sec[0], 1.5);
  EXPECT_DOUBLE_EQ(sec[1], 0.5);
  const auto vol = normalised_density({1, 1}, true);    // 2 points over area 4
  EXPECT_DOUBLE_EQ(vol[0], 2.0);
  EXPECT_DOUBLE_EQ(vol[1], 2.0 / 3.0);
  for (double v : normalised_density({0, 0, 0}, false)) EXPECT_EQ(v, 0.0);
}

TEST(AgglomerateStats, RadialSectionsFollowRegionCylinderAxes)
{
  Radial r;
  r.R = 1.0;
  r.nbins = 10;
  r.axis = 1;        // along y: c1 is x, c2 is z
  r.c1 = 0.5;
  r.c2 = -2.0;
  const double on_axis[3] = {0.5, 100.0, -2.0}, p[3] = {0.5 + 0.34, 7.0, -2.0}, out[3] = {3.0, 0.0, 0.0};
  EXPECT_EQ(r.bin(on_axis), 0);
  EXPECT_EQ(r.bin(p), 3);
  EXPECT_EQ(r.bin(out), 9);   // beyond R: the outermost section
}
