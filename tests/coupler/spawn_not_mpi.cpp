// A "solver" that never joins MPI (here: /bin/sleep) would leave MPI_Comm_spawn waiting forever.
// The coupler's watchdog must end the run with a message naming the cause instead.
// Expected: exit code 124 and "did not finish within 3 s" on stderr (tests/CMakeLists.txt).
#include "jkrflow/coupler/intercomm.h"

#include <cstdio>

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  jkrflow::coupler::SpawnRequest req;
  req.command = "sleep";
  req.args = {"300"};
  req.start_timeout_s = 3.0;
  MPI_Comm inter = jkrflow::coupler::spawn_peer(req, MPI_COMM_WORLD);
  std::printf("spawn_not_mpi: spawn returned (unexpected)\n");
  jkrflow::coupler::disconnect(inter, 5.0);
  MPI_Finalize();
  return 0;
}
