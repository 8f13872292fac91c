// M x N routing of particles between DEM ranks and CFD ranks: each particle goes only to the CFD
// ranks whose sub-domain bounding box, grown by a margin, holds it (or one of its periodic images),
// instead of to every rank (the all-reduce of CFDEMcoupling's particle arrays). The margin (at least
// a particle diameter) lets every CFD rank whose cells a particle's volume reaches see it.
// Plain data only: no LAMMPS, OpenFOAM or MPI types.
#pragma once

#include <array>
#include <vector>

namespace jkrflow {
namespace coupler {

struct Box {
  std::array<double, 3> lo{}, hi{};
  bool contains(const double *x, double margin) const
  {
    for (int d = 0; d < 3; d++)
      if (x[d] < lo[d] - margin || x[d] > hi[d] + margin) return false;
    return true;
  }
};

/// The periodic directions of the shared domain (the DEM box = the mesh's cyclic extent).
struct Periodicity {
  std::array<bool, 3> periodic{{false, false, false}};
  std::array<double, 3> length{{0.0, 0.0, 0.0}};
};

/// One copy of a particle for one CFD rank: the rank and the periodic shift that puts the
/// particle's position where that rank's box is (x + shift).
struct Destination {
  int rank;
  std::array<double, 3> shift;
};

class Router {
 public:
  Router() = default;
  Router(std::vector<Box> cfd_boxes, Periodicity periodicity, double margin);

  /// Every CFD rank (and shift) that must see a particle at x, in increasing rank order; each rank
  /// at most once (the image nearest the box wins). Empty: outside every box (outside the mesh).
  void destinations(const double *x, std::vector<Destination> &out) const;

  int ncfd() const { return int(boxes.size()); }
  double margin() const { return margin_; }

 private:
  std::vector<Box> boxes;
  Periodicity per;
  double margin_ = 0.0;
  std::vector<std::array<double, 3>> shifts;   // 0 first, then the periodic images' shifts
};

/// Send plan of one DEM rank: for each CFD rank, the local particle indices (in send order) and
/// their shifts; counts and displacements for an all-to-all. Built from Router::destinations.
struct SendPlan {
  std::vector<int> counts, displs;            // per CFD rank, in particles
  std::vector<int> index;                     // particle index of each record, grouped by rank
  std::vector<std::array<double, 3>> shift;   // periodic shift of each record
  std::vector<int> outside;                   // particles in no box

  void build(const Router &router, const double *x, int n, int stride = 3);
  int total() const { return int(index.size()); }
};

}  // namespace coupler
}  // namespace jkrflow
