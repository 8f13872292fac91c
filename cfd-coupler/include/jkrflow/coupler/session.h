// The coupling protocol after the Hello (protocol.h), as two session objects, one per side:
//   setup    DEM root -> CFD root: Setup (time steps, domain, fluid properties as the DEM side
//            has them); CFD root -> DEM root: Domain (its verdict, its fluid properties and every
//            CFD rank's sub-domain bounding box), shared with every rank of each side.
//   sample   (at the first step) and step (every N DEM steps): a Command from DEM root to CFD
//            root, then the particles (routed, Router) and back one sample per particle copy. A
//            step may ask the CFD side to write its fields after it (the last step of a LAMMPS
//            run, a step with a restart file), so that they are written with the function
//            objects' output of that step.
//   write    a Command (the DEM side writes a restart file): the CFD side writes its fields now, with
//            the DEM step, and answers an Ack (its time) once they are on disk.
//   stop     a Command; the CFD side writes its last fields, answers an Ack, and both disconnect.
// Every wait sleeps and has a timeout: a dead or silent peer is an error naming what was awaited.
// Plain data only: no LAMMPS or OpenFOAM types. C++11 (the OpenFOAM side compiles with it).
#pragma once

#include "jkrflow/coupler/layout.h"
#include "jkrflow/coupler/protocol.h"
#include "jkrflow/coupler/routing.h"

#include <mpi.h>

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace jkrflow {
namespace coupler {

struct Setup {
  double dt_dem = 0.0;
  std::int32_t steps_per_exchange = 0;   // N: the CFD time step is N dt_dem
  std::int32_t two_way = 1;              // 0: the fluid ignores the particles' forces
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  std::int32_t periodic[3] = {0, 0, 0};
  std::int32_t vorticity = 1;            // 0: no force on the DEM side reads omega_f (no lift, no torque): not sampled, sent as 0
  double rho_f = 0.0, mu_f = 0.0;        // as fix fluid/force has them (the CFD side checks)
  double margin = 0.0;                   // routing margin (>= the largest particle diameter)
  double idle_timeout_s = 3600.0;        // how long the CFD side waits for the next command
  std::int64_t step = 0;                 // the DEM step at the setup
  double time = 0.0;                     // the DEM time there
  std::int32_t restarted = 0;            // 1: the DEM side continues a coupled run from its restart
  std::int32_t lagged = 0;               // 1: the CFD side samples before its step (fix cfd/couple scheme lagged)
  double cfd_time = -1.0;                // then: the CFD time written with that restart
};
// Sent as bytes: plain data of a fixed layout (a change of it is a protocol_version change).
static_assert(std::is_trivially_copyable<Setup>::value, "Setup is sent as bytes");
static_assert(sizeof(Setup) == 144, "Setup's layout changed: bump protocol_version and update this size");

/// The CFD side's answer to write and stop: the time (and its DEM step) now on disk.
struct Ack {
  double time = 0.0;
  std::int64_t step = 0;
};

struct Domain {
  std::string error;                     // empty: the CFD side accepts the setup
  double rho_f = 0.0, mu_f = 0.0;
  std::vector<Box> boxes;                // one per CFD rank
};

enum class Command : std::int32_t { sample = 1, step = 2, stop = 3, write = 4 };

/// Per-phase wall times of one side, accumulated (seconds).
struct Timings {
  double pack = 0.0, wait = 0.0, unpack = 0.0;
  long exchanges = 0;
};

class DemSession {
 public:
  DemSession(MPI_Comm inter, MPI_Comm local, double timeout_s);

  /// Collective over the DEM side: sends setup, returns the CFD side's Domain (throws
  /// CouplingError with the CFD side's reason if it refuses).
  const Domain &setup(const Setup &s);

  /// Collective: one exchange. `records` holds n particle records (particle_width each, no
  /// shift applied); `samples` receives n samples (sample_width each; s_found 0 when no CFD rank
  /// holds the particle). cmd is Command::sample (no fluid step) or Command::step; write_after: the
  /// CFD side writes its fields after this step.
  void exchange(Command cmd, std::int64_t step, const double *records, int n, std::vector<double> &samples,
                bool write_after = false);

  /// Collective: the CFD side writes its fields now (with this DEM step); returns its Ack once they
  /// are on disk (the wait is the session's timeout).
  Ack write(std::int64_t step);

  /// Collective: tell the CFD side to finish and wait (up to the timeout) for its last write.
  /// Safe to call more than once.
  void stop(std::int64_t step);

  const Timings &timings() const { return times; }

 private:
  MPI_Comm inter, local;
  double timeout;
  int me;
  Domain domain;
  Setup config;
  Router router;
  SendPlan plan;
  Timings times;
  bool stopped = false;
  void command(Command cmd, std::int64_t step, std::int32_t flags = 0);
};

class CfdSession {
 public:
  CfdSession(MPI_Comm inter, MPI_Comm local, double timeout_s);

  /// Collective over the CFD side: receive the DEM side's setup.
  Setup receive_setup();
  /// Collective: send the verdict (error empty: accepted), the fluid properties and this rank's
  /// bounding box (gathered over the CFD ranks).
  void send_domain(const std::string &error, double rho_f, double mu_f, const Box &mine);

  /// Collective: wait for the next command (and its step number).
  Command next(std::int64_t &step);
  /// The last step command asked for the fields to be written after it.
  bool write_requested() const { return (flags & 1) != 0; }
  /// Collective: the particle records sent to this rank (particle_width each; positions already
  /// shifted into this rank's box), and after the fluid work the samples for them, in order.
  const std::vector<double> &receive_particles();
  void send_samples(const std::vector<double> &samples);
  /// After write or stop: the fields of `time` (written with the DEM step `step`) are on disk.
  void send_ack(double time, std::int64_t step);

  const Timings &timings() const { return times; }

 private:
  MPI_Comm inter, local;
  double timeout;
  int me;
  std::vector<double> records;
  std::vector<int> counts;   // doubles received from each DEM rank
  Timings times;
  std::int32_t flags = 0;    // of the last command
};

}  // namespace coupler
}  // namespace jkrflow
