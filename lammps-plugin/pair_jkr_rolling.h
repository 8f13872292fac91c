/* -*- c++ -*- -------------------------------------------------------------
   jkrflow: pair_style jkr/rolling — the adhesive contact of the paper's model
   (doc/pair_jkr_rolling.rst): a normal law chosen by keyword (JKR with hysteresis by default; Hertz,
   DMT), viscoelastic damping, tangential friction with the adhesive Coulomb limit, Krijt rolling
   resistance. The laws live in models/ (contact.h composes them; normal_laws.h lists the normal ones).
------------------------------------------------------------------------- */
#pragma once

#include "contact_graph.h"
#include "lammps_compat.h"
#include "material_input.h"
#include "models/contact.h"

#include "fix_neigh_history.h"
#include "neigh_list.h"
#include "pair.h"

#include <vector>

namespace LAMMPS_NS {
class PairJKRRolling : public Pair, public jkrflow::ContactGraph {
 public:
  PairJKRRolling(class LAMMPS *);
  ~PairJKRRolling() override;

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void setup() override;
  double single(int, int, int, int, double, double, double, double &) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void transfer_history(JKRFLOW_TRANSFER_HISTORY_ARGS) override;
  double memory_usage() override;
  void *extract(const char *, int &) override;

  // For fix wall/jkr: the particle material of a type (as given, before stiffness reduction)
  // and the reduction factor; valid once pair_coeff I I has been given.
  bool has_material(int type) const { return allocated && setflag[type][type]; }
  double youngs_modulus(int type) const { return material[type][type][Mat::E]; }
  double poisson_ratio(int type) const { return material[type][type][Mat::NU]; }
  double stiffness_reduction() const { return reduction; }
  jkrflow::damping::Size damping_size() const { return damping_size_; }
  int normal_law() const { return normal_; }   // index into jkrflow::contact::normal::Laws

  // For compute agglomerate (jkrflow::ContactGraph, through extract("jkrflow_contacts")): the live
  // contacts are those whose touch flag the last force computation left set (JKR contacts down to
  // -deltaC in tension, Hertz and DMT ones while overlapping).
  bool has_contacts() const override
  {
    return list != nullptr && fix_history != nullptr && fix_history->firstflag;
  }
  void for_each_contact(const std::function<void(int, int)> &f) const override
  {
    for (int ii = 0; ii < list->inum; ii++) {
      const int i = list->ilist[ii];
      const int *jlist = list->firstneigh[i];
      const int *touch = fix_history->firstflag[i];
      for (int jj = 0; jj < list->numneigh[i]; jj++)
        if (touch[jj]) f(i, jlist[jj] & NEIGHMASK);
    }
  }

 protected:
  // Input material per type (pair_coeff I I) or per explicitly given type pair (pair_coeff I J).
  using Mat = jkrflow::MaterialInput;
  double ***material;   // [i][j][Mat::N]
  std::vector<jkrflow::contact::Material> materials_;   // effective values per type pair, from init_one
  int ntypes1;
  double *maxrad, *minrad, *minmass;   // per type, of the atoms present at init
  bool any_adhesive, any_damped;       // feature set of the run, fixed at init (see compute)

  // pair_style keywords
  int normal_;               // the normal law: index into jkrflow::contact::normal::Laws
  int history_law_ = -1;     // the law whose slots the contact histories hold (-1: none yet)
  double reduction;          // stiffness reduction factor E_mod/E (1: real stiffness)
  jkrflow::damping::Size damping_size_;   // contact size of the damping stiffness (hertz: eq. 16)
  double impact_velocity;    // for the time-step check; <= 0: from the scene (see setup)
  double min_steps;          // steps per collision time below which setup() warns
  double warned_dt;          // last time step warned about (warn once per setting)
  bool check_overlap;        // scan for initial overlaps at the next compute
  bool reported;             // the reduced values were printed
  bool warned_unused_gamma = false;   // the law has no adhesion and a pair_coeff gave gamma > 0
  bool warned_unused_hysteresis = false;   // the law has no rolling resistance and one gave hysteresis > 0

  FixNeighHistory *fix_history;

  void allocate();
  void check_initial_overlaps();
  template <class NORMAL, bool DAMPED> void eval();
  void non_finite(int i, int j, double delta);
};

}  // namespace LAMMPS_NS
