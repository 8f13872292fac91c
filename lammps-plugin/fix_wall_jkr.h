/* -*- c++ -*- -------------------------------------------------------------
   jkrflow: fix wall/jkr — the contact law of pair_style jkr/rolling (models/contact.h) between
   spheres and a static wall: a pair of planes normal to x, y or z, or the inside of a cylinder
   along x, y or z (the pipe wall).
------------------------------------------------------------------------- */
#pragma once

#include "contact_graph.h"
#include "models/contact.h"

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixWallJKR : public Fix, public jkrflow::WallTouches {
 public:
  FixWallJKR(class LAMMPS *, int, char **);
  ~FixWallJKR() override;

  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_scalar() override;
  double memory_usage() override;
  void *extract(const char *, int &) override;

  // For compute agglomerate (jkrflow::WallTouches, through extract("jkrflow_wall_touches")).
  bool touching(int i) const override
  {
    for (int w = 0; w < nwall; w++)
      if (history[i][w * PER_WALL] != 0.0) return true;
    return false;
  }

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

 private:
  bool warned_empty = false;   // warn_if_empty (atom_checks.h) has warned
  bool warned_unused_gamma = false;   // the normal law has no adhesion and gamma > 0 was given
  enum { PLANE, CYLINDER };
  int wallstyle;
  int axis;                  // PLANE: normal direction; CYLINDER: axis direction (0, 1, 2)
  int nwall;                 // PLANE: up to 2 (lo and hi); CYLINDER: 1
  double lo, hi;             // PLANE positions (used only where has_lo / has_hi)
  bool has_lo, has_hi;
  double c1, c2, rcyl;       // CYLINDER: axis position in the other two directions, radius
  // wall and interface material
  double E_wall, nu_wall, restitution, mu, gamma, hysteresis;

  int normal_;                                          // the pair style's normal law (normal_laws.h)
  std::vector<jkrflow::contact::Material> materials_;   // per particle type, built at init
  bool any_adhesive, any_damped;
  double energy;             // elastic energy in the wall contacts of this rank (last step)

  // per atom and wall: touch flag, then the contact history
  static constexpr int PER_WALL = 1 + jkrflow::contact::HISTORY_SIZE;
  int size_history;          // nwall * PER_WALL
  double **history;

  // distance from the wall to the centre of a sphere at x, and the normal from wall to centre
  double wall_distance(int w, const double *x, double *n) const;
  template <class NORMAL, bool DAMPED> void eval();
  void check_start();
};

}  // namespace LAMMPS_NS
