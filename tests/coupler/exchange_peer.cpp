// A stand-in CFD side for the routing/exchange test: CFD rank r of n owns the slab
// [r/n, (r+1)/n) x [0,1) x [0,1) of a unit cube periodic in x. For every particle record
// (id, x, y, z) received it answers (id, its rank, 1 if its slab holds the position, x).
#include "jkrflow/coupler/exchange.h"
#include "jkrflow/coupler/intercomm.h"

#include <cstdio>

namespace cpl = jkrflow::coupler;

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  int rank, size;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm inter = MPI_COMM_NULL;
  try {
    inter = cpl::parent_intercomm();
    cpl::handshake(inter, MPI_COMM_WORLD, cpl::Role::cfd, 30.0);
    int ndem = 0;
    MPI_Comm_remote_size(inter, &ndem);
    std::vector<double> none, recv, answers;
    std::vector<int> zero(ndem, 0), counts;
    cpl::exchange(inter, none, zero, recv, counts, 30.0, "receiving particles");
    std::vector<int> back(ndem);
    for (int p = 0, k = 0; p < ndem; p++) {
      back[p] = counts[p];   // 4 values per record in, 4 out
      for (int m = 0; m < counts[p]; m += 4, k += 4) {
        const double x = recv[k + 1];
        const bool mine = x >= double(rank) / size && x < double(rank + 1) / size;
        answers.insert(answers.end(), {recv[k], double(rank), mine ? 1.0 : 0.0, x});
      }
    }
    std::vector<int> dummy;
    cpl::exchange(inter, answers, back, recv, dummy, 30.0, "returning answers");
  } catch (const cpl::CouplingError &e) {
    std::fprintf(stderr, "exchange_peer: %s\n", e.what());
  }
  cpl::disconnect(inter);
  MPI_Finalize();
  return 0;
}
