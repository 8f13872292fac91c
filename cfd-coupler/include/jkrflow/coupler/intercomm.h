// Setting up the DEM <-> CFD intercommunicator: the DEM side spawns the solver (so the solver gets
// an MPI_COMM_WORLD of its own, which OpenFOAM's Pstream requires), then both sides
// exchange a versioned Hello. Every wait has a timeout and sleeps between polls, so a dead or
// silent peer ends the run with an error instead of a hang, and a waiting side leaves the CPU free.
#pragma once

#include "jkrflow/coupler/protocol.h"

#include <mpi.h>

#include <string>
#include <vector>

namespace jkrflow {
namespace coupler {

struct SpawnRequest {
  std::string command;              // executable (absolute, relative, or found on PATH)
  std::vector<std::string> args;    // its arguments
  int nprocs = 1;                   // number of solver ranks
  double start_timeout_s = 120.0;   // the solver must join (MPI_Init) within this; <= 0: no limit
  // jkrflow-launch (default_launcher()) to start each solver rank through; empty: spawn the
  // solver itself. Through the launcher, a solver rank that ends before the handshake, or at any
  // time before stop, ends the wait at once with its exit status and last stderr lines.
  std::string launcher;
  std::string source;               // a bash file the launcher sources first (needs launcher)
};

/// The jkrflow-launch to use: $JKRFLOW_LAUNCH (a path, or a name on PATH; throws CouplingError
/// if it is neither), else the one built with this library, else one on PATH; empty if none.
std::string default_launcher();

/// Collective over `local`: start the peer program and return the intercommunicator to it.
/// Throws CouplingError (on every rank of `local`) if the program is missing or fails to start;
/// ends the process with a message if it has not joined within request.start_timeout_s
/// (e.g. a program that never calls MPI_Init).
MPI_Comm spawn_peer(const SpawnRequest &request, MPI_Comm local, int root = 0);

/// On the spawned side: the intercommunicator to the parent; throws if not started by spawn.
MPI_Comm parent_intercomm();

/// Collective over `local` (and the peer's side): exchange Hellos between the two roots, share the
/// peer's Hello with every local rank, and check it; then each root sends its side's process IDs
/// and host names, and the other root watches those on its host (watch_processes). Returns the
/// peer's Hello.
/// Throws CouplingError naming the cause (wrong magic, version mismatch, unexpected role, timeout).
Hello handshake(MPI_Comm inter, MPI_Comm local, Role my_role, double timeout_s = 60.0,
                std::int32_t my_version = protocol_version);

/// Wait for a request to complete: 200 polls that yield the core, then sleeps with back-off
/// between polls (20 us .. 2 ms), so the waiting side does not spin a core the other side needs. Returns false on timeout (the request
/// is then cancelled). timeout_s <= 0: wait forever.
/// A point-to-point request is cancelled on timeout; pass cancellable = false for collectives
/// (they cannot be cancelled: the caller must end the run). Also returns false, at once, when a
/// watched peer process has ended (watch_processes; peer_failure() then says which).
bool wait_for(MPI_Request &request, double timeout_s, MPI_Status *status = MPI_STATUS_IGNORE,
              bool cancellable = true);

/// Watch the peer's processes (those on this host) while waiting: an MPI runtime does not always
/// tear a job down when a spawned process dies, and a wait would otherwise run to its timeout.
void watch_processes(const std::vector<long> &pids);
/// Why the last wait gave up early (a watched process ended), or empty.
std::string peer_failure();
/// After a wait timed out: why the peer may be silent, for the message. The watched peer
/// processes that are stopped ("the peer process N is stopped (SIGSTOP, a debugger or a
/// suspended job)"), or "did it die?" when none is.
std::string silence_reason();
/// A number of seconds as %g (10, not 10.000000).
std::string format_seconds(double s);

/// The solver ranks' reports (launch_report.h) of the current spawn, described: the rank that
/// failed by itself (an exit status) before those ended by a signal, then the lowest rank
/// ("solver rank 0 (pid 123) exited with status 1; its last lines ..."); empty if none has ended.
std::string ended_solver();

/// Remove this spawn's report folder (a run that ends on an error; disconnect does it otherwise).
void forget_launch_reports();

/// Collective: disconnect and free the intercommunicator (guarded by a watchdog of timeout_s).
void disconnect(MPI_Comm &inter, double timeout_s = 60.0);

}  // namespace coupler
}  // namespace jkrflow
