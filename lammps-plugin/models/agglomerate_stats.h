// jkrflow: the paper's agglomerate statistics (Haervig et al. 2018, §3.5-3.9) from agglomerate
// sizes and radial positions. Pure functions: used by compute agglomerate and the unit tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace jkrflow {
namespace agglomerate {

// Global numbers of one configuration. An agglomerate has at least 2 particles; a particle not
// in contact with another is a single.
struct Summary {
  double n_agglomerates = 0;   // agglomerates (size >= 2)
  double fraction = 0;         // particles in agglomerates / particles
  double mean_size = 0;        // particles in agglomerates / agglomerates (0 when none)
  double max_size = 0;         // largest agglomerate (1 when there is none but particles exist)
};

// sizes: the size of every agglomerate (each >= 2); n: particles in all.
inline Summary summarise(const std::vector<double> &sizes, double n)
{
  Summary s;
  double in_agg = 0.0;
  for (double k : sizes) {
    in_agg += k;
    s.max_size = std::max(s.max_size, k);
  }
  s.n_agglomerates = double(sizes.size());
  if (n > 0) {
    s.fraction = in_agg / n;
    if (s.max_size == 0.0) s.max_size = 1.0;
  }
  if (!sizes.empty()) s.mean_size = in_agg / s.n_agglomerates;
  return s;
}

// Number of agglomerates of size 1, 2, ..., nmax (the last bin holds every size >= nmax).
inline std::vector<double> size_histogram(const std::vector<double> &sizes, double n, int nmax)
{
  std::vector<double> h(nmax, 0.0);
  double in_agg = 0.0;
  for (double k : sizes) {
    in_agg += k;
    h[std::min<long>(long(k), nmax) - 1] += 1.0;
  }
  h[0] += n - in_agg;   // the singles
  return h;
}

// Radial sections of a cylinder: nbins annuli of equal width in r/R (the paper's 10 sections).
struct Radial {
  int axis = 0;                // 0, 1, 2: the cylinder axis is along x, y or z
  double c1 = 0, c2 = 0;       // the axis position in the other two directions (in order)
  double R = 1;
  int nbins = 10;

  // Section of a point; points at r >= R go in the outermost section.
  int bin(const double *x) const
  {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    const double p = x[std::min(a, b)] - c1, q = x[std::max(a, b)] - c2;
    const int k = int(std::sqrt(p * p + q * q) / R * nbins);
    return std::min(k, nbins - 1);
  }
};

// C_r/C per section from the counts per section. The density of section k is its count over its
// area, proportional to (k+1)^2 - k^2 = 2k + 1. C is the mean of the section densities (the
// paper's "average number density in the different radial sections") or, with by_volume, the
// count over the whole cross-section. All zero when there is nothing to count.
inline std::vector<double> normalised_density(const std::vector<double> &counts, bool by_volume)
{
  const int n = int(counts.size());
  std::vector<double> d(n);
  double total = 0.0, mean = 0.0;
  for (int k = 0; k < n; k++) {
    d[k] = counts[k] / (2.0 * k + 1.0);
    total += counts[k];
    mean += d[k] / n;
  }
  const double C = by_volume ? total / (double(n) * n) : mean;
  for (double &v : d) v = C > 0.0 ? v / C : 0.0;
  return d;
}

}  // namespace agglomerate
}  // namespace jkrflow
