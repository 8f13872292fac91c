// jkrflow-launch: what fix cfd/couple spawns in place of the solver itself.
//
//   jkrflow-launch REPORT_DIR [--source FILE] -- SOLVER [ARGS...]
//
// It starts SOLVER as its child (after sourcing FILE in bash when --source is given, e.g.
// OpenFOAM's etc/bashrc), passes the solver's stderr through while it keeps the last lines, and
// when the solver ends writes REPORT_DIR/rank<R>.exit (launch_report.h): pid, exit status or
// signal, those lines. A solver that dies before it joins MPI leaves MPI_Comm_spawn waiting
// forever in the DEM job; that report lets the DEM side end the run at once, naming the cause.
//
// The launcher itself never joins MPI: the child inherits the launch environment Open MPI set for
// this process and calls MPI_Init in its place. The child dies with the launcher (PDEATHSIG), and
// the signals a job launcher sends to end a run are passed on to it.
#include "jkrflow/coupler/launch_report.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <string>
#include <vector>

namespace {

volatile sig_atomic_t child_pid = 0;

void forward(int sig)
{
  if (child_pid > 0) kill(pid_t(child_pid), sig);
}

void write_all(int fd, const char *data, std::size_t n)
{
  while (n > 0) {
    const ssize_t w = write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;   // stderr gone: keep collecting, the report still gets written
    data += w;
    n -= std::size_t(w);
  }
}

int usage()
{
  std::fprintf(stderr, "usage: jkrflow-launch REPORT_DIR [--source FILE] -- SOLVER [ARGS...]\n");
  return 2;
}

int solver_rank()
{
  for (const char *name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
    if (const char *v = std::getenv(name)) return std::atoi(v);
  return -1;
}

}  // namespace

int main(int argc, char **argv)
{
  if (argc < 4) return usage();
  const std::string dir = argv[1];
  std::string source;
  int k = 2;
  if (std::strcmp(argv[k], "--source") == 0) {
    if (k + 1 >= argc) return usage();
    source = argv[k + 1];
    k += 2;
  }
  if (k >= argc || std::strcmp(argv[k], "--") != 0 || k + 1 >= argc) return usage();
  std::vector<char *> cmd(argv + k + 1, argv + argc);

  // With --source, bash sources FILE with no positional arguments (OpenFOAM's bashrc reads its
  // own), then replaces itself by the solver.
  static const char script[] =
      "f=$1; shift; cmd=(\"$@\"); set --; source \"$f\" >/dev/null 2>&1; exec \"${cmd[@]}\"";
  std::vector<char *> exec_argv;
  std::string bash = "/bin/bash", dash_c = "-c", script_s = script, name = "jkrflow-launch";
  if (!source.empty()) {
    exec_argv = {&bash[0], &dash_c[0], &script_s[0], &name[0], &source[0]};
  }
  exec_argv.insert(exec_argv.end(), cmd.begin(), cmd.end());
  exec_argv.push_back(nullptr);

  int err[2];
  if (pipe2(err, O_CLOEXEC) != 0) {
    std::perror("jkrflow-launch: pipe");
    return 127;
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("jkrflow-launch: fork");
    return 127;
  }
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);   // the launcher died before prctl took effect
    dup2(err[1], STDERR_FILENO);
    execvp(exec_argv[0], exec_argv.data());
    std::fprintf(stderr, "jkrflow-launch: cannot run '%s': %s\n", exec_argv[0], std::strerror(errno));
    _exit(127);
  }
  child_pid = pid;
  close(err[1]);
  struct sigaction sa {};
  sa.sa_handler = forward;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  for (int sig : {SIGTERM, SIGINT, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2}) sigaction(sig, &sa, nullptr);

  // Pass stderr through; keep its last lines (each cut at 400 characters).
  constexpr std::size_t keep_lines = 40, max_len = 400;
  std::deque<std::string> last;
  std::string partial;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(err[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    write_all(STDERR_FILENO, buf, std::size_t(n));
    for (ssize_t i = 0; i < n; i++) {
      if (buf[i] == '\n') {
        last.push_back(partial);
        partial.clear();
        if (last.size() > keep_lines) last.pop_front();
      } else if (partial.size() < max_len) {
        partial += buf[i];
      }
    }
  }
  if (!partial.empty()) last.push_back(partial);
  int wstatus = 0;
  while (waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
  }

  jkrflow::coupler::LaunchReport report;
  report.pid = long(pid);
  report.rank = solver_rank();
  report.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
  report.signal = WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : 0;
  report.lines.assign(last.begin(), last.end());
  // Written whole, then renamed: a reader never sees half a report.
  const std::string path = jkrflow::coupler::launch_report_path(dir, report.rank < 0 ? int(pid) : report.rank);
  const std::string tmp = path + ".tmp";
  if (FILE *f = std::fopen(tmp.c_str(), "w")) {
    const std::string text = jkrflow::coupler::format_launch_report(report);
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    if (std::fclose(f) == 0 && ok) std::rename(tmp.c_str(), path.c_str());
  }
  if (report.signal != 0) {
    signal(report.signal, SIG_DFL);
    kill(getpid(), report.signal);
  }
  return report.status;
}
