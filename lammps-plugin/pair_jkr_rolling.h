/* -*- c++ -*- -------------------------------------------------------------
   jkrflow: pair_style jkr/rolling — JKR adhesive contact of spheres with hysteresis and
   viscoelastic damping (DESIGN-physics.md §1). The law itself lives in models/.
------------------------------------------------------------------------- */
#pragma once

#include "pair.h"

namespace LAMMPS_NS {
class FixNeighHistory;

class PairJKRRolling : public Pair {
 public:
  PairJKRRolling(class LAMMPS *);
  ~PairJKRRolling() override;

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;

 protected:
  // Material of a type (pair_coeff I I) or of an explicitly given type pair (pair_coeff I J).
  double **youngs, **poisson, **restitution, **gamma;
  // Per type pair, derived at init_one: effective modulus and damping beta.
  double **Eeff, **beta;
  double *maxrad;    // largest radius of each type, for the cutoff
  bool any_adhesive, any_damped;   // feature set of the run, fixed at init (see compute)

  FixNeighHistory *fix_history;
  int size_history;

  void allocate();
  template <bool ADHESIVE, bool DAMPED> void eval();
};

}  // namespace LAMMPS_NS
