/* -*- c++ -*- -------------------------------------------------------------
   jkrflow: compute agglomerate — agglomerates as connected components of the graph of live
   contacts of pair_style jkr/rolling, across MPI ranks and periodic boundaries; deposition on
   fix wall/jkr walls; the paper's statistics and radial number densities C_r/C.
------------------------------------------------------------------------- */
#pragma once

#include "contact_graph.h"
#include "models/agglomerate_stats.h"
#include "union_find.h"

#include "compute.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class ComputeAgglomerate : public Compute {
 public:
  ComputeAgglomerate(class LAMMPS *, int, char **);
  ~ComputeAgglomerate() override;

  void init() override;
  void compute_vector() override;
  void compute_array() override;
  void compute_peratom() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

  // Layout of the outputs (also used by fix jkrflow/hdf5 to name its datasets).
  enum Vec { N_AGG, FRACTION, MEAN_SIZE, MAX_SIZE, FRACTION_DEPOSITED, N_PARTICLES, N_CONTACTS,
             N_DEPOSITED_AGG, N_SCALARS };
  enum Col { R_MID, C_PARTICLES, C_AGGLOMERATES, N_IN_SECTION, AGG_IN_SECTION, N_COLS };
  static const char *vector_name(int i);
  static const char *array_name(int j);
  int histogram_bins() const { return nhist; }
  bool has_radial() const { return radial_on; }
  bool normalised_by_volume() const { return by_volume; }
  const jkrflow::agglomerate::Radial &radial_sections() const { return radial; }

 private:
  bool warned_empty = false;   // warn_if_empty (atom_checks.h) has warned
  jkrflow::ContactGraph *pair;          // the pair style's live contacts (contact_graph.h)
  std::vector<std::string> wall_ids;   // fix wall/jkr IDs; empty with 'auto': all of them
  std::vector<jkrflow::WallTouches *> walls;
  bool walls_auto;

  bool radial_on, by_volume;
  jkrflow::agglomerate::Radial radial;
  int nhist;                            // size histogram: sizes 1..nhist (last: >= nhist)

  bigint analysed;                      // step of the last analysis (-1: none)
  jkrflow::UnionFind sets;
  std::vector<double> label;            // per local atom (owned + ghost): agglomerate id so far
  std::vector<double> degree;           // per local atom: live contacts
  std::vector<double> cmin;             // per set root: smallest label
  enum { COMM_LABEL, COMM_DEGREE } comm_mode;
  int changed_by_comm;                  // a reverse comm lowered an owner's label
  int nmax;
  double **agg;                         // per owned atom: id, size, deposited

  void analyse();
  void propagate_labels(int nall);
  void minimum_image(double *d) const;
};

}  // namespace LAMMPS_NS
