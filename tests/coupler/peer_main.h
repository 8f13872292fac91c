// What the stand-in CFD solvers of the coupler tests share (test_peer, exchange_peer,
// mixed_fluid_peer): started by MPI_Comm_spawn, each joins MPI, takes the intercommunicator to
// the parent that spawned it, shakes hands as the CFD side, does its own work, then disconnects
// and leaves MPI. A CouplingError on the way is printed and ends the work.
#pragma once

#include "jkrflow/coupler/intercomm.h"

#include <functional>

namespace jkrflow {
namespace coupler {
namespace test {

struct Peer {
  int rank = 0, size = 1;           // in the peer's own MPI_COMM_WORLD (the CFD ranks only)
  MPI_Comm inter = MPI_COMM_NULL;   // to the parent
  Hello parent;                     // the parent's Hello
  std::int32_t version = protocol_version;   // the version this peer spoke in the handshake
};

struct PeerSettings {
  const char *name;                 // prefixes its error messages
  double handshake_timeout_s = 30.0;
  // Exit status after a CouplingError: a stand-in for a real solver fails as one would (the
  // launcher reports the status); a peer of a gtest exits 0 so that only the test's own
  // assertions decide the parent's result.
  int error_status = 0;
};

/// The peer's main(): "--protocol N" in argv makes it speak version N in the handshake (an
/// out-of-date solver); the rest of argv is the peer's own. Returns the exit status.
int peer_main(int argc, char **argv, const PeerSettings &settings, const std::function<void(const Peer &)> &work);

}  // namespace test
}  // namespace coupler
}  // namespace jkrflow
