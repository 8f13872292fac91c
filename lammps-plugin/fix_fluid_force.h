/* -*- c++ -*- -------------------------------------------------------------
   jkrflow: fix fluid/force — drag, lift and fluid torque on spheres (doc/fix_fluid_force.rst) from
   a fluid sample per particle: a prescribed analytic field, or the per-atom array of another fix
   (the CFD coupler). Keeps the time-average of the fluid force over the current coupling interval.
------------------------------------------------------------------------- */
#pragma once

#include "models/drag_integration.h"
#include "models/fluid_field.h"
#include "models/fluid_force.h"

#include "fix.h"

namespace LAMMPS_NS {

class FixFluidForce : public Fix {
 public:
  FixFluidForce(class LAMMPS *, int, char **);
  ~FixFluidForce() override;

  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_vector(int) override;
  int modify_param(int, char **) override;
  double memory_usage() override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

  // The coupling interval's average (for fix cfd/couple): array_atom columns 4-6 hold the fluid
  // impulse on each atom since the last reset divided by average_steps() steps of dt (setup()
  // explains the half-step weights), so m dv = N dt F_avg exactly under velocity Verlet.
  void reset_average();
  int average_steps() const { return nsum; }
  double fluid_density() const { return rho_f; }
  double fluid_viscosity() const { return mu; }
  // Whether any term reads the fluid vorticity omega_f of the sample (shear lift, the relative spin
  // of the rotational lift and of the torque).
  bool uses_vorticity() const { return lift_shear || lift_rotation || fluid_torque; }
  // The ID of the fix the sample comes from (nullptr for a prescribed field).
  const char *source_fix() const { return prescribed ? nullptr : source_id; }

  // Per-atom output columns (array_atom, 1-based in the input): 1-3 fluid force, 4-6 its average
  // over the coupling interval, 7-9 fluid torque, 10 drag coefficient k (F_drag = k (u_f - v)),
  // 11 its average over the coupling interval (the implicit momentum source's coefficient).
  enum { FX = 0, AVG = 3, TQ = 6, K = 9, KAVG = 10, NCOLS = 11 };

 private:
  bool warned_empty = false;   // warn_if_empty (atom_checks.h) has warned
  double rho_f, mu, nu;
  jkrflow::fluid::Drag drag_law;
  bool lift_shear, lift_rotation, fluid_torque;
  bool prescribed;                 // a field of models/fluid_field.h, else a source fix
  jkrflow::field::Field field;
  double alpha_prescribed;         // fluid volume fraction with a prescribed field
  char *source_id;
  class Fix *source;
  double dt_fraction;              // warn above this fraction of the shortest response time
  jkrflow::drag::Integration integration;   // drag_integration explicit | exponential
  bool buoyancy;                   // add -rho_f V_p g
  double gravity[3];
  jkrflow::drag::BSO bso_prescribed;

  double **fsum;                   // per atom: sums of the fluid force (3) and of k since the last reset
  static constexpr int NSUM = 4;
  static constexpr int NCACHE = 12;  // a Coefficients as doubles (exchange and restart)
  static constexpr int NRESTART = 3 + 3 + 1 + NSUM + NCACHE;   // per atom in restart files: F, T, k, the sums, the coefficients
  static constexpr int NRESTART_V2 = 3 + 3 + 1 + NSUM + 11;    // files whose coefficients were kept without bounds
  static constexpr int NRESTART_OLD = 3 + 3 + 1 + NSUM;        // files written before the coefficients were kept
  bool restored;                   // read from a restart file: the first setup reuses the stored force
  bool computed;                   // a force has been computed (what a restart file stores is valid)
  // per atom: the BSO coefficients of its last phi (source fix + BSO), and the lift and torque
  // coefficients, kept within coeff_tol
  jkrflow::fluid::Kept *kept;
  double coeff_tol;                // relative tolerance on the squared magnitudes (0: every change)
  bool keep_restored_coefficients; // the restart file's coefficients were computed with this fix's settings
  double nrefresh, nlift;          // this rank's coefficient evaluations and lift/torque particle-steps
  int nsum;
  double total[3];                 // fluid force on the group this step (this rank)
  bool warned_re, first_step;
  bool in_setup;                   // post_force called from setup()
  double re_max_local;             // largest Re_p of this rank's particles since the last check
  bool warned_order;               // check_force_order has warned
  static constexpr int RE_CHECK_EVERY = 100;

  template <jkrflow::fluid::Drag DRAG> void eval_drag();
  template <jkrflow::fluid::Drag DRAG, bool SRC, bool LIFT> void eval_in();
  template <jkrflow::fluid::Drag DRAG, bool SRC, bool LIFT, bool STEP> void eval();
  void interval_weights(bool step, int &open, double &inv_n) const;
  void relax_exponential();
  void check_force_order();
  // Ends the run: [[noreturn]] keeps its call in the particle loop from costing the loop its
  // registers (the compiler need not reload what the call might have changed).
  [[noreturn]] void bad_alpha(int i, double alpha);
  void report_non_finite();
  void check_time_step();
  void pack_cache(int i, double *buf) const;
  double terms_code() const;
  void unpack_cache(int i, const double *buf);
};

}  // namespace LAMMPS_NS
