// Variable-size all-to-all between the DEM ranks and the CFD ranks over their intercommunicator:
// nonblocking MPI collectives waited on with the coupler's sleeping, timed-out wait, so a side
// that waits leaves the CPU to the other and a dead peer ends the run with an error, not a hang.
#pragma once

#include <mpi.h>

#include <vector>

namespace jkrflow {
namespace coupler {

/// Collective over both groups of `inter`. Each rank sends sendcounts[r] doubles to remote rank r
/// (blocks consecutive in `send`) and receives what every remote rank sent it: recv holds the
/// blocks in remote rank order, recvcounts their sizes. Throws CouplingError naming `what` when
/// the peer has not answered within timeout_s (<= 0: wait forever).
void exchange(MPI_Comm inter, const std::vector<double> &send, const std::vector<int> &sendcounts,
              std::vector<double> &recv, std::vector<int> &recvcounts, double timeout_s, const char *what);

/// Wall time spent waiting inside exchange() since the start (the idle share of this side).
double exchange_wait_seconds();

}  // namespace coupler
}  // namespace jkrflow
