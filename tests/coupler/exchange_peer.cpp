// A stand-in CFD side for the routing/exchange test: CFD rank r of n owns the slab
// [r/n, (r+1)/n) x [0,1) x [0,1) of a unit cube periodic in x. For every particle record
// (id, x, y, z) received it answers (id, its rank, 1 if its slab holds the position, x).
#include "jkrflow/coupler/exchange.h"
#include "peer_main.h"

namespace cpl = jkrflow::coupler;

int main(int argc, char **argv)
{
  return cpl::test::peer_main(argc, argv, {"exchange_peer"}, [](const cpl::test::Peer &peer) {
    int ndem = 0;
    MPI_Comm_remote_size(peer.inter, &ndem);
    std::vector<double> none, recv, answers;
    std::vector<int> zero(ndem, 0), counts;
    cpl::exchange(peer.inter, none, zero, recv, counts, 30.0, "receiving particles");
    std::vector<int> back(ndem);
    for (int p = 0, k = 0; p < ndem; p++) {
      back[p] = counts[p];   // 4 values per record in, 4 out
      for (int m = 0; m < counts[p]; m += 4, k += 4) {
        const double x = recv[k + 1];
        const bool mine = x >= double(peer.rank) / peer.size && x < double(peer.rank + 1) / peer.size;
        answers.insert(answers.end(), {recv[k], double(peer.rank), mine ? 1.0 : 0.0, x});
      }
    }
    std::vector<int> dummy;
    cpl::exchange(peer.inter, answers, back, recv, dummy, 30.0, "returning answers");
  });
}
