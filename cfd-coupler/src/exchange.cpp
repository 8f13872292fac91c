#include "jkrflow/coupler/exchange.h"

#include "jkrflow/coupler/intercomm.h"

#include <string>

namespace jkrflow {
namespace coupler {

namespace {
double waited = 0.0;

void wait_or_throw(MPI_Request &request, double timeout_s, const char *what)
{
  const double t0 = MPI_Wtime();
  const bool ok = wait_for(request, timeout_s, MPI_STATUS_IGNORE, false);
  waited += MPI_Wtime() - t0;
  if (!ok && !peer_failure().empty()) throw CouplingError(std::string("while ") + what + ", " + peer_failure());
  if (!ok)
    throw CouplingError(std::string("no answer from the peer within ") + format_seconds(timeout_s) + " s while " +
                        what + " (" + silence_reason() + ")");
}
}  // namespace

double exchange_wait_seconds() { return waited; }

void exchange(MPI_Comm inter, const std::vector<double> &send, const std::vector<int> &sendcounts,
              std::vector<double> &recv, std::vector<int> &recvcounts, double timeout_s, const char *what)
{
  int nremote = 0;
  MPI_Comm_remote_size(inter, &nremote);
  if (int(sendcounts.size()) != nremote)
    throw CouplingError(std::string(what) + ": " + std::to_string(sendcounts.size()) + " send counts for " +
                        std::to_string(nremote) + " peer ranks");
  recvcounts.assign(nremote, 0);
  MPI_Request req;
  MPI_Ialltoall(sendcounts.data(), 1, MPI_INT, recvcounts.data(), 1, MPI_INT, inter, &req);
  wait_or_throw(req, timeout_s, what);

  std::vector<int> sdispl(nremote, 0), rdispl(nremote, 0);
  for (int r = 1; r < nremote; r++) {
    sdispl[r] = sdispl[r - 1] + sendcounts[r - 1];
    rdispl[r] = rdispl[r - 1] + recvcounts[r - 1];
  }
  const int nrecv = nremote ? rdispl[nremote - 1] + recvcounts[nremote - 1] : 0;
  recv.resize(nrecv);
  double none[1] = {0.0};   // MPI wants valid buffers even for empty blocks
  MPI_Ialltoallv(send.empty() ? none : send.data(), sendcounts.data(), sdispl.data(), MPI_DOUBLE,
                 recv.empty() ? none : recv.data(), recvcounts.data(), rdispl.data(),
                 MPI_DOUBLE, inter, &req);
  wait_or_throw(req, timeout_s, what);
}

}  // namespace coupler
}  // namespace jkrflow
