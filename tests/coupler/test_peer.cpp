// A stand-in CFD solver for the coupler tests: spawned by the test, it does the CFD side of the
// handshake and reports its own MPI_COMM_WORLD to the parent.
//   test_peer [--protocol N]   (N != protocol_version simulates an out-of-date solver)
#include "jkrflow/coupler/intercomm.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace cpl = jkrflow::coupler;

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  std::int32_t version = cpl::protocol_version;
  for (int i = 1; i + 1 < argc; i++)
    if (std::strcmp(argv[i], "--protocol") == 0) version = std::atoi(argv[i + 1]);

  int rank, size;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm inter = MPI_COMM_NULL;
  try {
    inter = cpl::parent_intercomm();
    const cpl::Hello parent = cpl::handshake(inter, MPI_COMM_WORLD, cpl::Role::cfd, 30.0, version);
    // Every child tells parent rank 0: its world rank, its world size, and the parent's rank count.
    const int report[3] = {rank, size, parent.nranks};
    MPI_Send(report, 3, MPI_INT, 0, 7100, inter);
  } catch (const cpl::CouplingError &e) {
    if (rank == 0) std::fprintf(stderr, "test_peer: %s\n", e.what());
  }
  cpl::disconnect(inter);
  MPI_Finalize();
  return 0;
}
