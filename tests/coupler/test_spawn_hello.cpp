// Spawn + versioned hello across the DEM <-> CFD intercommunicator (cfd-coupler/intercomm.h).
// Run under 1 and 2 parent ranks (see tests/CMakeLists.txt).
#include "jkrflow/coupler/intercomm.h"

#include <gtest/gtest.h>

#include <string>

namespace cpl = jkrflow::coupler;

namespace {

// A test peer starts in about 0.3 s; past this the watchdog ends the test with a named error.
constexpr double kStartTimeout = 30.0;

int world_size()
{
  int n;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}
int world_rank()
{
  int r;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

// Spawn `nchildren` test peers, handshake, and collect each child's report on parent rank 0.
void spawn_and_check(int nchildren)
{
  cpl::SpawnRequest req;
  req.command = JKRFLOW_TEST_PEER;
  req.nprocs = nchildren;
  req.start_timeout_s = kStartTimeout;
  MPI_Comm inter = cpl::spawn_peer(req, MPI_COMM_WORLD);
  ASSERT_NE(inter, MPI_COMM_NULL);

  int remote = 0;
  MPI_Comm_remote_size(inter, &remote);
  EXPECT_EQ(remote, nchildren);

  const cpl::Hello peer = cpl::handshake(inter, MPI_COMM_WORLD, cpl::Role::dem, 30.0);
  // Every parent rank gets the peer's Hello, not only the root.
  EXPECT_EQ(peer.version, cpl::protocol_version);
  EXPECT_EQ(peer.role, static_cast<int>(cpl::Role::cfd));
  EXPECT_EQ(peer.nranks, nchildren);

  if (world_rank() == 0) {
    for (int k = 0; k < nchildren; k++) {
      int report[3] = {-1, -1, -1};
      MPI_Request rq;
      MPI_Irecv(report, 3, MPI_INT, k, 7100, inter, &rq);
      ASSERT_TRUE(cpl::wait_for(rq, 30.0)) << "child " << k << " did not report";
      EXPECT_EQ(report[0], k);
      // The children's MPI_COMM_WORLD holds only the children: what OpenFOAM's -parallel needs.
      EXPECT_EQ(report[1], nchildren);
      EXPECT_EQ(report[2], world_size());
    }
  }
  cpl::disconnect(inter);
  EXPECT_EQ(inter, MPI_COMM_NULL);
}

}  // namespace

TEST(SpawnHello, OneChild) { spawn_and_check(1); }

TEST(SpawnHello, TwoChildrenHaveTheirOwnWorld) { spawn_and_check(2); }

TEST(SpawnHello, VersionMismatchIsAClearErrorOnEveryRank)
{
  cpl::SpawnRequest req;
  req.command = JKRFLOW_TEST_PEER;
  req.args = {"--protocol", std::to_string(cpl::protocol_version + 98)};
  req.start_timeout_s = kStartTimeout;
  MPI_Comm inter = cpl::spawn_peer(req, MPI_COMM_WORLD);
  std::string what;
  try {
    cpl::handshake(inter, MPI_COMM_WORLD, cpl::Role::dem, 30.0);
  } catch (const cpl::CouplingError &e) {
    what = e.what();
  }
  EXPECT_NE(what.find("protocol version mismatch"), std::string::npos) << what;
  EXPECT_NE(what.find("v" + std::to_string(cpl::protocol_version + 98)), std::string::npos) << what;
  cpl::disconnect(inter);
}

TEST(SpawnHello, MissingSolverIsNamed)
{
  cpl::SpawnRequest req;
  req.command = "/nonexistent/lesDemFoam";
  std::string what;
  try {
    cpl::spawn_peer(req, MPI_COMM_WORLD);
  } catch (const cpl::CouplingError &e) {
    what = e.what();
  }
  EXPECT_NE(what.find("/nonexistent/lesDemFoam"), std::string::npos) << what;
  EXPECT_NE(what.find("not found"), std::string::npos) << what;
}

TEST(SpawnHello, ZeroRanksRejected)
{
  cpl::SpawnRequest req;
  req.command = JKRFLOW_TEST_PEER;
  req.nprocs = 0;
  EXPECT_THROW(cpl::spawn_peer(req, MPI_COMM_WORLD), cpl::CouplingError);
}

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  // Only rank 0 prints; every rank's failures still set the exit code.
  if (world_rank() != 0) {
    auto &listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int rc = RUN_ALL_TESTS();
  MPI_Finalize();
  return rc;
}
