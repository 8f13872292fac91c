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
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <iterator>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <string>
#include <vector>

namespace {

volatile sig_atomic_t child_pid = 0;
const int passed_on[] = {SIGTERM, SIGINT, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2};

volatile sig_atomic_t forwarded = 0;   // a signal this launcher passed on to the solver

void forward(int sig)
{
  forwarded = sig;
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

int solver_rank()
{
  for (const char *name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
    if (const char *v = std::getenv(name)) return std::atoi(v);
  return -1;
}

// Written whole, then renamed: a reader never sees half a report. A report that cannot be
// written is said on stderr (the DEM side then only has the solver's exit to go by).
void write_report(const std::string &dir, const jkrflow::coupler::LaunchReport &report)
{
  const std::string path = jkrflow::coupler::launch_report_path(dir, report.rank < 0 ? int(report.pid) : report.rank);
  const std::string tmp = path + ".tmp";
  const std::string text = jkrflow::coupler::format_launch_report(report);
  FILE *f = std::fopen(tmp.c_str(), "w");
  bool ok = f && std::fwrite(text.data(), 1, text.size(), f) == text.size();
  ok = (f && std::fclose(f) == 0) && ok && std::rename(tmp.c_str(), path.c_str()) == 0;
  // (No folder: the DEM side has finished with it after a normal stop.)
  if (!ok && errno != ENOENT)
    std::fprintf(stderr, "jkrflow-launch: cannot write the report %s: %s\n", path.c_str(), std::strerror(errno));
}

// The launcher's own failure (before the solver ran): reported like a solver's, status 127.
int fail(const std::string &dir, const std::string &what)
{
  std::fprintf(stderr, "jkrflow-launch: %s\n", what.c_str());
  jkrflow::coupler::LaunchReport r;
  r.pid = long(getpid());
  r.rank = solver_rank();
  r.status = 127;
  r.lines = {"jkrflow-launch: " + what};
  if (!dir.empty()) {
    write_report(dir, r);
    usleep(300000);   // as after a solver's failure: the DEM side reads the report first
  }
  return 127;
}

}  // namespace

int main(int argc, char **argv)
{
  signal(SIGPIPE, SIG_IGN);    // a closed stderr must not end the launcher before it reports
  signal(SIGCHLD, SIG_DFL);    // inherited as ignored, the solver's status would be lost
  const std::string dir = argc > 1 ? argv[1] : "";
  const char *usage = "usage: jkrflow-launch REPORT_DIR [--source FILE] -- SOLVER [ARGS...]";
  if (argc < 4) return fail(dir, usage);
  std::string source;
  int k = 2;
  if (std::strcmp(argv[k], "--source") == 0) {
    if (k + 1 >= argc) return fail(dir, usage);
    source = argv[k + 1];
    k += 2;
  }
  if (k >= argc || std::strcmp(argv[k], "--") != 0 || k + 1 >= argc) return fail(dir, usage);
  std::vector<char *> cmd(argv + k + 1, argv + argc);

  // With --source, bash sources FILE with no positional arguments (OpenFOAM's bashrc reads its
  // own) and its noise hidden, then replaces itself by the solver. A FILE that ends the shell is
  // named (the EXIT trap), not left as a silent status.
  static const char script[] =
      "_jkrflow_f=$1; shift; _jkrflow_cmd=(\"$@\"); set --; "
      "[ -r \"$_jkrflow_f\" ] || { echo \"jkrflow-launch: cannot read $_jkrflow_f\" >&2; exit 127; }; "
      "trap '_jkrflow_s=$?; echo \"jkrflow-launch: sourcing $_jkrflow_f ended the shell (status $_jkrflow_s)\" >&2; "
      "exit $((_jkrflow_s ? _jkrflow_s : 127))' EXIT; "
      "source \"$_jkrflow_f\" >/dev/null 2>&1; trap - EXIT; exec \"${_jkrflow_cmd[@]}\"";
  std::vector<char *> exec_argv;
  std::string bash = "/bin/bash", dash_c = "-c", script_s = script, name = "jkrflow-launch";
  if (!source.empty()) exec_argv = {&bash[0], &dash_c[0], &script_s[0], &name[0], &source[0]};
  exec_argv.insert(exec_argv.end(), cmd.begin(), cmd.end());
  exec_argv.push_back(nullptr);

  int err[2];
  if (pipe2(err, O_CLOEXEC) != 0) return fail(dir, std::string("pipe: ") + std::strerror(errno));
  // The handlers are in place before the child exists, with the signals held until its pid is
  // known: a signal sent at any time reaches the solver.
  sigset_t hold, old;
  sigemptyset(&hold);
  for (int sig : passed_on) sigaddset(&hold, sig);
  sigprocmask(SIG_BLOCK, &hold, &old);
  struct sigaction sa {};
  sa.sa_handler = forward;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  struct sigaction inherited[std::size(passed_on)];
  for (std::size_t i = 0; i < std::size(passed_on); i++) sigaction(passed_on[i], &sa, &inherited[i]);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return fail(dir, std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // The solver gets the dispositions the launcher inherited (e.g. SIGHUP ignored under nohup).
    for (std::size_t i = 0; i < std::size(passed_on); i++) sigaction(passed_on[i], &inherited[i], nullptr);
    signal(SIGPIPE, SIG_DFL);
    sigprocmask(SIG_SETMASK, &old, nullptr);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);   // the launcher died before prctl took effect
    dup2(err[1], STDERR_FILENO);
    execvp(exec_argv[0], exec_argv.data());
    std::fprintf(stderr, "jkrflow-launch: cannot run '%s': %s\n", exec_argv[0], std::strerror(errno));
    _exit(127);
  }
  child_pid = pid;
  sigprocmask(SIG_SETMASK, &old, nullptr);
  close(err[1]);

  // Pass stderr through and keep its last lines (each cut at 400 characters), until the solver
  // has ended: a process it started may hold the pipe open (and even write to it) for longer, so
  // once the solver is gone the pipe is drained for at most 0.5 s.
  constexpr std::size_t keep_lines = 40, max_len = 400;
  std::deque<std::string> last;
  std::string partial;
  char buf[4096];
  int wstatus = 0;
  bool ended = false;
  using clock = std::chrono::steady_clock;
  clock::time_point deadline;
  // Has the solver ended? (without reaping it: the signals stop going to its pid before its pid
  // is freed for reuse)
  auto reap = [&](int options) {
    siginfo_t info{};
    if (waitid(P_PID, id_t(pid), &info, WEXITED | WNOWAIT | options) != 0 || info.si_pid != pid) return false;
    sigprocmask(SIG_BLOCK, &hold, nullptr);
    child_pid = 0;
    sigprocmask(SIG_SETMASK, &old, nullptr);
    while (waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
    }
    ended = true;
    deadline = clock::now() + std::chrono::milliseconds(500);
    return true;
  };
  for (;;) {
    if (!ended) reap(WNOHANG);
    int wait_ms = 100;
    if (ended) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - clock::now()).count();
      if (left <= 0) break;
      wait_ms = int(left);
    }
    pollfd pfd{err[0], POLLIN, 0};
    const int ready = poll(&pfd, 1, wait_ms);
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) continue;
    const ssize_t n = read(err[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;   // EOF: every writer is gone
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
  while (!ended) {   // EOF or a poll error before the exit: wait for it
    if (!reap(0) && errno != EINTR) break;
  }
  if (!partial.empty()) last.push_back(partial);

  jkrflow::coupler::LaunchReport report;
  report.pid = long(pid);
  report.rank = solver_rank();
  report.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
  report.signal = WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : 0;
  report.lines.assign(last.begin(), last.end());
  write_report(dir, report);
  // Also on the terminal, at once (the MPI runtime may end this process soon): when the DEM side
  // is gone, nobody reads the report. Not for a signal passed on from the runtime's teardown.
  if (report.signal != 0 && report.signal != forwarded)
    std::fprintf(stderr, "jkrflow-launch: solver rank %d (pid %ld) was ended by signal %d (%s)\n", report.rank,
                 report.pid, report.signal, strsignal(report.signal));
  // A failure: give the DEM side (polling every 0.1 s) time to read the report before the MPI
  // runtime, seeing this process end, tears the job down.
  if (report.status != 0) usleep(300000);
  if (report.signal != 0) {
    const struct rlimit no_core {0, 0};
    setrlimit(RLIMIT_CORE, &no_core);   // the solver's core file, if any, is the one to keep
    signal(report.signal, SIG_DFL);
    sigset_t one;
    sigemptyset(&one);
    sigaddset(&one, report.signal);
    sigprocmask(SIG_UNBLOCK, &one, nullptr);
    kill(getpid(), report.signal);
  }
  return report.status;
}
