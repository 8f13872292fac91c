// A stand-in CFD solver for the coupler tests: spawned by the test, it does the CFD side of the
// handshake and reports its own MPI_COMM_WORLD to the parent.
//   test_peer [--protocol N]   (N != protocol_version simulates an out-of-date solver)
#include "peer_main.h"

namespace cpl = jkrflow::coupler;

int main(int argc, char **argv)
{
  return cpl::test::peer_main(argc, argv, {"test_peer"}, [](const cpl::test::Peer &peer) {
    // Every child tells parent rank 0: its world rank, its world size, and the parent's rank count.
    const int report[3] = {peer.rank, peer.size, peer.parent.nranks};
    MPI_Send(report, 3, MPI_INT, 0, 7100, peer.inter);
  });
}
