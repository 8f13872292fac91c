/* -*- c++ -*- -------------------------------------------------------------
   jkrflow: fix cfd/couple — two-way coupling with a CFD solver that LAMMPS spawns
   (MPI_Comm_spawn). Every N steps it sends each particle (id, position, velocity,
   radius, the interval-averaged fluid force of fix fluid/force) to the CFD ranks whose
   sub-domains hold it and receives the fluid sample (u_f, omega_f, alpha_f) that fix fluid/force
   uses until the next exchange: it is that fix's fluid field source (field fix ID).
------------------------------------------------------------------------- */
#pragma once

#include "fix.h"

#include <memory>
#include <string>
#include <vector>

namespace jkrflow {
namespace coupler {
class DemSession;
}
}  // namespace jkrflow

namespace LAMMPS_NS {

class FixCfdCouple : public Fix {
 public:
  FixCfdCouple(class LAMMPS *, int, char **);
  ~FixCfdCouple() override;

  int setmask() override;
  void init() override;
  void setup_pre_force(int) override;
  void pre_force(int) override;
  void end_of_step() override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  double compute_vector(int) override;
  double memory_usage() override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;

  // Ends the CFD side (sends stop, disconnects); called by the destructor and, through an
  // MPI_COMM_SELF attribute, at MPI_Finalize if LAMMPS ends on an error first.
  void shutdown();

 private:
  bool warned_empty = false;   // warn_if_empty (atom_checks.h) has warned
  std::string command;                 // solver executable and its arguments (split on blanks)
  std::vector<std::string> extra_args; // the 'args' keyword's words
  std::string case_dir;
  std::string arg_template;  // the arguments appended to the solver's ('arg_template'; default: lesDemFoam's)
  bool arg_template_given = false;   // 'arg_template none' appends nothing
  std::string environment;   // bash file the launcher sources before starting the solver
  int ncfd;
  std::string force_id;
  class FixFluidForce *fluid;
  bool two_way;
  bool lagged;   // scheme lagged: the CFD side samples before its step and steps while the DEM side runs
  bool vorticity_sent;   // the solver was started to sample the vorticity (a reader of it existed then)
  bool vorticity_needed() const;
  double timeout, margin;
  MPI_Comm inter;
  std::unique_ptr<jkrflow::coupler::DemSession> session;
  std::vector<double> records, samples;
  std::vector<char> unsampled;         // per atom: created since the last exchange (no sample yet)
  bool any_unsampled;                  // this rank has such atoms
  bigint last_exchange;                // the DEM step of the last exchange (-1: none)
  bigint written_step;                 // the step whose fields the solver wrote ahead of a restart file (-1: none)
  double written_time;                 // their CFD time
  // The coupled state of a restart file this run continues from (restart()): every N, the step
  // the restart was written at, the step of the fluid's state then, the CFD time written with it
  // (< 0: none), the time step
  bool restored;
  double restored_state[5];
  int keyval;                          // MPI_COMM_SELF attribute that calls shutdown()
  double dt_started;                   // the time step the solver was set up with
  double t_exchange;                   // wall time in exchange(), all of them
  bigint nexchange;
  bigint base_exchanges;               // the counters at the start of the current run
  double base_exchange, base_wait, base_pack;

  void start();
  void check_restart_intervals();
  void exchange(bool advance);
  [[noreturn]] void coupling_error(const char *what);
};

}  // namespace LAMMPS_NS
