// jkrflow-launch on its own (no MPI): the report it writes when its solver ends, the exit status
// and signal it passes on, the stderr it passes through, and the environment file it sources.
#include "jkrflow/coupler/launch_report.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>

using namespace jkrflow::coupler;

namespace {
struct Launch : ::testing::Test {
  std::string dir;
  void SetUp() override
  {
    char templ[] = "/tmp/jkrflow-test-launch-XXXXXX";
    ASSERT_NE(mkdtemp(templ), nullptr);
    dir = templ;
  }
  void TearDown() override { std::system(("rm -rf " + dir).c_str()); }
  // Run the launcher on `solver` (a shell command); returns its wait status.
  int launch(const std::string &solver, const std::string &source = "", const std::string &rank = "0")
  {
    const std::string cmd = "OMPI_COMM_WORLD_RANK=" + rank + " " + JKRFLOW_LAUNCHER + " " + dir +
                            (source.empty() ? "" : " --source " + source) + " -- /bin/sh -c '" + solver + "' 2>" +
                            dir + "/stderr";
    return std::system(cmd.c_str());
  }
  std::string file(const std::string &name)
  {
    std::ifstream in(dir + "/" + name);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
};
}  // namespace

TEST(LaunchReport, RoundTrip)
{
  LaunchReport r;
  r.pid = 42;
  r.rank = 3;
  r.status = 1;
  r.lines = {"--> FOAM FATAL ERROR:", "    cannot open case directory", ""};
  char templ[] = "/tmp/jkrflow-test-report-XXXXXX";
  ASSERT_NE(mkstemp(templ), -1);
  std::ofstream(templ) << format_launch_report(r);
  LaunchReport back;
  ASSERT_TRUE(read_launch_report(templ, back));
  unlink(templ);
  EXPECT_EQ(back.pid, 42);
  EXPECT_EQ(back.rank, 3);
  EXPECT_EQ(back.status, 1);
  EXPECT_EQ(back.signal, 0);
  EXPECT_EQ(back.lines, r.lines);
  const std::string text = describe_launch_report(back);
  EXPECT_NE(text.find("exited with status 1; its last lines on stderr:"), std::string::npos) << text;
  EXPECT_NE(text.find("cannot open case directory"), std::string::npos) << text;
}

TEST(LaunchReport, IncompleteFileIsNotAReport)
{
  char templ[] = "/tmp/jkrflow-test-report-XXXXXX";
  ASSERT_NE(mkstemp(templ), -1);
  std::ofstream(templ) << "pid 42\nrank 0\n";
  LaunchReport r;
  EXPECT_FALSE(read_launch_report(templ, r));
  unlink(templ);
}

TEST_F(Launch, ExitStatusAndLastStderrLines)
{
  const int w = launch("echo first >&2; for i in $(seq 1 60); do echo line $i >&2; done; exit 7", "", "2");
  ASSERT_TRUE(WIFEXITED(w));
  EXPECT_EQ(WEXITSTATUS(w), 7);                        // passed on
  EXPECT_NE(file("stderr").find("first"), std::string::npos);   // passed through, all of it
  EXPECT_NE(file("stderr").find("line 60"), std::string::npos);
  LaunchReport r;
  ASSERT_TRUE(read_launch_report(launch_report_path(dir, 2), r));
  EXPECT_EQ(r.rank, 2);
  EXPECT_EQ(r.status, 7);
  ASSERT_EQ(r.lines.size(), 40u);                     // the last 40 kept
  EXPECT_EQ(r.lines.front(), "line 21");
  EXPECT_EQ(r.lines.back(), "line 60");
}

TEST_F(Launch, SignalIsReportedAndPassedOn)
{
  const int w = launch("kill -USR1 $$");
  ASSERT_TRUE(WIFEXITED(w));   // std::system's shell reports a signalled child as 128 + signal
  EXPECT_EQ(WEXITSTATUS(w), 128 + SIGUSR1);
  LaunchReport r;
  ASSERT_TRUE(read_launch_report(launch_report_path(dir, 0), r));
  EXPECT_EQ(r.signal, SIGUSR1);
  EXPECT_NE(describe_launch_report(r).find("was ended by signal 10"), std::string::npos);
}

TEST_F(Launch, EnvironmentFileIsSourcedWithoutTheSolversArguments)
{
  // The file sees no positional arguments (OpenFOAM's bashrc reads its own from them), and the
  // names it sets do not replace the solver.
  std::ofstream(dir + "/env.sh") << "export JKRFLOW_MARK=\"sourced with $# arguments\"; f=x; cmd=(true)\n";
  const int w = launch("echo \"$JKRFLOW_MARK\" >&2", dir + "/env.sh");
  ASSERT_TRUE(WIFEXITED(w));
  EXPECT_EQ(WEXITSTATUS(w), 0);
  EXPECT_NE(file("stderr").find("sourced with 0 arguments"), std::string::npos) << file("stderr");
}

TEST_F(Launch, MissingSolverIsReported)
{
  const std::string cmd = std::string("OMPI_COMM_WORLD_RANK=0 ") + JKRFLOW_LAUNCHER + " " + dir +
                          " -- /nonexistent/solver 2>/dev/null";
  const int w = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(w));
  EXPECT_EQ(WEXITSTATUS(w), 127);
  LaunchReport r;
  ASSERT_TRUE(read_launch_report(launch_report_path(dir, 0), r));
  EXPECT_EQ(r.status, 127);
  ASSERT_FALSE(r.lines.empty());
  EXPECT_NE(r.lines.back().find("cannot run '/nonexistent/solver'"), std::string::npos) << r.lines.back();
}

TEST_F(Launch, ReportsAtOnceWhenAProcessTheSolverStartedHoldsItsStderr)
{
  // The solver leaves a background process with its stderr: the launcher must not wait for it.
  const auto t0 = std::chrono::steady_clock::now();
  // (It also keeps writing, every 20 ms: the drain after the solver's end is bounded in time.)
  const int w = launch("(while :; do echo busy >&2; sleep 0.02; done) & echo $! > " + dir +
                       "/bg.pid; echo started >&2; exit 4");
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(w));
  EXPECT_EQ(WEXITSTATUS(w), 4);
  EXPECT_LT(secs, 5.0);
  LaunchReport r;
  ASSERT_TRUE(read_launch_report(launch_report_path(dir, 0), r));
  EXPECT_EQ(r.status, 4);
  std::system(("kill $(cat " + dir + "/bg.pid) >/dev/null 2>&1").c_str());
}

TEST_F(Launch, AnEnvironmentFileThatEndsTheShellIsNamed)
{
  std::ofstream(dir + "/env0.sh") << "exit 0\n";   // even with status 0: a failure (127)
  const int w0 = launch("echo never >&2", dir + "/env0.sh");
  ASSERT_TRUE(WIFEXITED(w0));
  EXPECT_EQ(WEXITSTATUS(w0), 127);
  EXPECT_EQ(launch("echo never >&2", dir + "/missing.sh"), 127 << 8);   // unreadable: named, 127
  EXPECT_NE(file("stderr").find("cannot read " + dir + "/missing.sh"), std::string::npos) << file("stderr");
  std::ofstream(dir + "/env.sh") << "exit 3\n";
  const int w = launch("echo never >&2", dir + "/env.sh");
  ASSERT_TRUE(WIFEXITED(w));
  EXPECT_EQ(WEXITSTATUS(w), 3);
  LaunchReport r;
  ASSERT_TRUE(read_launch_report(launch_report_path(dir, 0), r));
  ASSERT_FALSE(r.lines.empty());
  EXPECT_NE(r.lines.back().find("sourcing " + dir + "/env.sh ended the shell (status 3)"), std::string::npos)
      << r.lines.back();
}
