#include "peer_main.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace jkrflow {
namespace coupler {
namespace test {

int peer_main(int argc, char **argv, const PeerSettings &settings, const std::function<void(const Peer &)> &work)
{
  MPI_Init(&argc, &argv);
  Peer peer;
  for (int i = 1; i + 1 < argc; i++)
    if (std::strcmp(argv[i], "--protocol") == 0) peer.version = std::atoi(argv[i + 1]);
  MPI_Comm_rank(MPI_COMM_WORLD, &peer.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &peer.size);
  int status = 0;
  try {
    peer.inter = parent_intercomm();
    peer.parent = handshake(peer.inter, MPI_COMM_WORLD, Role::cfd, settings.handshake_timeout_s, peer.version);
    work(peer);
  } catch (const CouplingError &e) {
    // Every rank reports: a failure of one rank's exchange is not lost; the ranks of a
    // collective failure say the same.
    if (peer.size > 1) std::fprintf(stderr, "%s (rank %d of %d): %s\n", settings.name, peer.rank, peer.size, e.what());
    else std::fprintf(stderr, "%s: %s\n", settings.name, e.what());
    status = settings.error_status;
  }
  disconnect(peer.inter);
  MPI_Finalize();
  return status;
}

}  // namespace test
}  // namespace coupler
}  // namespace jkrflow
