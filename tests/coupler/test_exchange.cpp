// M x N exchange over a real intercommunicator: DEM ranks route random particles with the Router
// to spawned stand-in CFD ranks (exchange_peer.cpp, slabs along periodic x) and get one answer per
// copy back, in send order. Each particle must be answered by exactly the ranks the brute-force
// rule names, exactly one of them must own it, and the shifted positions must lie in the slab.
// Run as DEM np x CFD n = 1x1, 2x1, 1x2, 2x2 (tests/CMakeLists.txt).
#include "jkrflow/coupler/exchange.h"
#include "jkrflow/coupler/intercomm.h"
#include "jkrflow/coupler/routing.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

namespace cpl = jkrflow::coupler;

static int ncfd = 1;

TEST(Exchange, EveryParticleIsAnsweredByTheRanksItWasRoutedToAndOwnedOnce)
{
  int me;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  cpl::SpawnRequest req;
  req.command = JKRFLOW_EXCHANGE_PEER;
  req.nprocs = ncfd;
  req.start_timeout_s = 30.0;
  MPI_Comm inter = cpl::spawn_peer(req, MPI_COMM_WORLD);
  cpl::handshake(inter, MPI_COMM_WORLD, cpl::Role::dem, 30.0);

  std::vector<cpl::Box> boxes(ncfd);
  for (int r = 0; r < ncfd; r++) {
    boxes[r].lo = {double(r) / ncfd, 0.0, 0.0};
    boxes[r].hi = {double(r + 1) / ncfd, 1.0, 1.0};
  }
  cpl::Periodicity per;
  per.periodic = {true, false, false};
  per.length = {1.0, 1.0, 1.0};
  const double margin = 0.05;
  const cpl::Router router(boxes, per, margin);

  std::mt19937 rng(100 + me);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 300;
  std::vector<double> x(3 * n);
  for (auto &v : x) v = u(rng);
  x[0] = 0.99;   // one near the cyclic boundary on every rank
  cpl::SendPlan plan;
  plan.build(router, x.data(), n);
  std::vector<double> send;
  std::vector<int> counts(ncfd);
  for (int r = 0; r < ncfd; r++) counts[r] = 4 * plan.counts[r];
  for (int k = 0; k < plan.total(); k++) {
    const int i = plan.index[k];
    send.insert(send.end(), {double(1000 * me + i), x[3 * i] + plan.shift[k][0], x[3 * i + 1] + plan.shift[k][1],
                             x[3 * i + 2] + plan.shift[k][2]});
  }
  std::vector<double> recv, answers;
  std::vector<int> rc, ac;
  cpl::exchange(inter, send, counts, recv, rc, 30.0, "sending particles");
  EXPECT_TRUE(recv.empty());
  cpl::exchange(inter, std::vector<double>(), std::vector<int>(ncfd, 0), answers, ac, 30.0, "receiving answers");
  ASSERT_EQ(int(answers.size()), 4 * plan.total());

  std::vector<int> owned(n, 0), copies(n, 0);
  for (int k = 0; k < plan.total(); k++) {
    const double *a = &answers[4 * k];
    const int i = plan.index[k];
    EXPECT_EQ(a[0], double(1000 * me + i));            // answers come back in send order
    int r = 0;
    while (k >= plan.displs[r] + plan.counts[r]) r++;
    EXPECT_EQ(a[1], double(r));                          // from the rank it was sent to
    EXPECT_GE(a[3], boxes[r].lo[0] - margin);            // the image sent lies in that rank's box
    EXPECT_LE(a[3], boxes[r].hi[0] + margin);
    owned[i] += int(a[2]);
    copies[i]++;
  }
  for (int i = 0; i < n; i++) {
    EXPECT_EQ(owned[i], 1) << "particle " << i;
    int expect = 0;
    for (int r = 0; r < ncfd; r++) {
      bool near = false;
      for (double s : {-1.0, 0.0, 1.0}) {
        const double y[3] = {x[3 * i] + s, x[3 * i + 1], x[3 * i + 2]};
        near = near || boxes[r].contains(y, margin);
      }
      expect += near;
    }
    EXPECT_EQ(copies[i], expect) << "particle " << i;
  }
  cpl::disconnect(inter);
}

int main(int argc, char **argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  MPI_Init(&argc, &argv);
  if (const char *n = std::getenv("JKRFLOW_TEST_NCFD")) ncfd = std::atoi(n);
  const int rc = RUN_ALL_TESTS();
  MPI_Finalize();
  return rc;
}
