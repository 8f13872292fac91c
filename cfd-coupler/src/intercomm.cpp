#include "jkrflow/coupler/intercomm.h"
#include "jkrflow/coupler/launch_report.h"
#include "jkrflow/coupler/watchdog.h"

#include <dirent.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <cstdio>
#include <fstream>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <thread>

namespace jkrflow {
namespace coupler {

const char *role_name(std::int32_t role)
{
  switch (static_cast<Role>(role)) {
    case Role::dem: return "DEM (LAMMPS)";
    case Role::cfd: return "CFD solver";
  }
  return "unknown";
}

namespace {

bool is_executable(const std::string &path)
{
  struct stat st;
  return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(path.c_str(), X_OK) == 0;
}

// Resolve a command the way a shell would: a name with a '/' as given, otherwise along PATH.
std::string resolve_command(const std::string &command)
{
  if (command.find('/') != std::string::npos) return is_executable(command) ? command : std::string();
  const char *path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + command;
    if (is_executable(candidate)) return candidate;
  }
  return std::string();
}

// Every rank learns rank root's verdict: an error message (empty: fine).
void share_error(std::string &message, MPI_Comm comm, int root)
{
  int n = static_cast<int>(message.size());
  MPI_Bcast(&n, 1, MPI_INT, root, comm);
  message.resize(n);
  if (n > 0) MPI_Bcast(&message[0], n, MPI_CHAR, root, comm);
}

}  // namespace

namespace {
std::vector<long> watched;
std::string failure;
std::string report_dir;    // where this spawn's launchers report (root of the DEM side only)

// The reports present in report_dir (complete ones only).
std::vector<LaunchReport> launch_reports()
{
  std::vector<LaunchReport> out;
  if (report_dir.empty()) return out;
  DIR *d = opendir(report_dir.c_str());
  if (!d) return out;
  while (dirent *e = readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() < 5 || name.compare(name.size() - 5, 5, ".exit") != 0) continue;
    LaunchReport r;
    if (read_launch_report(report_dir + "/" + name, r)) out.push_back(r);
  }
  closedir(d);
  return out;
}

std::string describe(const LaunchReport &r)
{
  return "solver rank " + std::to_string(r.rank) + " (pid " + std::to_string(r.pid) + ") " + describe_launch_report(r);
}

void remove_folder(const std::string &dir)
{
  for (int attempt = 0; attempt < 2; attempt++) {   // twice: a report renamed in meanwhile
    if (DIR *d = opendir(dir.c_str())) {
      while (dirent *e = readdir(d)) {
        const std::string name = e->d_name;
        if (name != "." && name != "..") unlink((dir + "/" + name).c_str());
      }
      closedir(d);
    }
    if (rmdir(dir.c_str()) == 0 || errno != ENOTEMPTY) return;
  }
}

void remove_reports()
{
  if (report_dir.empty()) return;
  remove_folder(report_dir);
  report_dir.clear();
}

// Report folders are named jkrflow-launch-<host>-<pid of the DEM root>-XXXXXX. A run that ends
// on an error (MPI_Abort) leaves its folder: the next spawn on the same host removes this user's
// folders whose run has ended.
const char report_prefix[] = "jkrflow-launch-";
std::string host_name()
{
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  std::string h = host;
  for (char &c : h)
    if (c == '-' || c == '/') c = '_';
  return h;
}
void remove_stale_report_folders(const std::string &tmp)
{
  DIR *d = opendir(tmp.c_str());
  if (!d) return;
  const std::string mine = report_prefix + host_name() + "-";
  std::vector<std::string> stale;
  while (dirent *e = readdir(d)) {
    const std::string name = e->d_name;
    if (name.compare(0, mine.size(), mine) != 0) continue;
    struct stat st;
    const std::string path = tmp + "/" + name;
    if (lstat(path.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != getuid()) continue;
    const long pid = std::atol(name.c_str() + mine.size());
    if (pid > 0 && kill(pid_t(pid), 0) != 0 && errno == ESRCH) stale.push_back(path);
  }
  closedir(d);
  for (const std::string &s : stale) remove_folder(s);
}

// A process that has exited (gone, or a zombie not yet reaped).
bool process_ended(long pid)
{
  if (kill(pid_t(pid), 0) != 0) return errno == ESRCH;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const std::size_t close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && (line[close + 2] == 'Z' || line[close + 2] == 'X');
}

bool peers_alive()
{
  const std::string ended = ended_solver();
  if (!ended.empty()) {
    failure = "the " + ended;
    remove_reports();
    return false;
  }
  for (long pid : watched)
    if (process_ended(pid)) {
      failure = "the peer process " + std::to_string(pid) + " has ended (crashed or exited early)";
      // Its launcher writes the report just after the process ends: give it a moment.
      for (int k = 0; k < 20 && !report_dir.empty(); k++) {
        for (const LaunchReport &r : launch_reports())
          if (r.pid == pid) {
            failure = "the " + describe(r);
            remove_reports();
            return false;
          }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      return false;
    }
  return true;
}
}  // namespace

void watch_processes(const std::vector<long> &pids) { watched = pids; }
std::string peer_failure() { return failure; }

std::string silence_reason()
{
  std::string out;
  for (long pid : watched) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    const std::size_t close = line.rfind(')');
    if (close == std::string::npos || close + 2 >= line.size()) continue;
    const char state = line[close + 2];
    if (state == 'T' || state == 't')
      out += (out.empty() ? "" : "; ") + std::string("the peer process ") + std::to_string(pid) +
             " is stopped (SIGSTOP, a debugger or a suspended job)";
  }
  return out.empty() ? "did it die?" : out;
}

std::string format_seconds(double s)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

void forget_launch_reports() { remove_reports(); }

std::string ended_solver()
{
  std::vector<LaunchReport> reports = launch_reports();
  if (reports.empty()) return std::string();
  // The rank that failed on its own (an exit status) before those the MPI runtime then ended
  // (a signal), then the lowest rank.
  std::sort(reports.begin(), reports.end(), [](const LaunchReport &a, const LaunchReport &b) {
    const bool fa = a.signal == 0 && a.status != 0, fb = b.signal == 0 && b.status != 0;
    return fa != fb ? fa : a.rank < b.rank;
  });
  std::string text = describe(reports.front());
  if (reports.size() > 1) text += "\n(and " + std::to_string(reports.size() - 1) + " more solver rank(s) ended)";
  return text;
}

std::string default_launcher()
{
  const char *env = std::getenv("JKRFLOW_LAUNCH");
  if (env && *env) {
    std::string path = resolve_command(env);   // a name is looked up on PATH
    if (path.empty())
      throw CouplingError("JKRFLOW_LAUNCH=" + std::string(env) + " is not an executable file (jkrflow-launch)");
    if (path[0] != '/') {   // the spawn resolves a relative path elsewhere
      char *full = realpath(path.c_str(), nullptr);
      if (full) path = full;
      std::free(full);
    }
    return path;
  }
  if (is_executable(JKRFLOW_LAUNCHER_PATH)) return JKRFLOW_LAUNCHER_PATH;   // the build's
  return resolve_command("jkrflow-launch");                                 // an installed one
}

bool wait_for(MPI_Request &request, double timeout_s, MPI_Status *status, bool cancellable)
{
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto last_check = start;
  failure.clear();
  // A short phase of polls that yield the core (replies within the exchange come in microseconds),
  // then sleeps growing from 20 us to 2 ms: a long wait (the other side computing) costs no CPU
  // and adds at most ~2 ms of latency.
  for (int k = 0; k < 200; k++) {
    int done = 0;
    MPI_Test(&request, &done, status);
    if (done) return true;
    std::this_thread::yield();
  }
  auto pause = std::chrono::microseconds(20);
  for (;;) {
    int done = 0;
    MPI_Test(&request, &done, status);
    if (done) return true;
    const auto now = clock::now();
    const bool late = timeout_s > 0.0 && std::chrono::duration<double>(now - start).count() > timeout_s;
    bool dead = false;
    if ((!watched.empty() || !report_dir.empty()) && now - last_check > std::chrono::milliseconds(100)) {
      last_check = now;
      dead = !peers_alive();
    }
    if (late || dead) {
      if (cancellable) {
        MPI_Cancel(&request);
        MPI_Request_free(&request);
      }
      return false;
    }
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(2000));
  }
}

MPI_Comm spawn_peer(const SpawnRequest &request, MPI_Comm local, int root)
{
  int me;
  MPI_Comm_rank(local, &me);

  std::string error, resolved;
  if (me == root) {
    if (request.nprocs < 1)
      error = "number of solver ranks must be >= 1 (got " + std::to_string(request.nprocs) + ")";
    else if ((resolved = resolve_command(request.command)).empty())
      error = "solver '" + request.command + "' not found or not executable (PATH searched)";
    else if (!request.launcher.empty() && !is_executable(request.launcher))
      error = "the launcher '" + request.launcher + "' is not an executable file";
    else if (!request.source.empty() && request.launcher.empty())
      error = "an environment file to source needs the launcher (jkrflow-launch)";
    else if (!request.source.empty() && access(request.source.c_str(), R_OK) != 0)
      error = "the environment file '" + request.source + "' cannot be read";
  }
  share_error(error, local, root);
  if (!error.empty()) throw CouplingError(error);

  // Through the launcher: each solver rank reports its end into a fresh folder.
  std::string program = resolved;
  std::vector<std::string> args = request.args;
  if (me == root && !request.launcher.empty()) {
    remove_reports();
    const char *tmpdir = std::getenv("TMPDIR");
    const std::string tmp = tmpdir && *tmpdir ? tmpdir : "/tmp";
    remove_stale_report_folders(tmp);
    std::string templ = tmp + "/" + report_prefix + host_name() + "-" + std::to_string(long(getpid())) + "-XXXXXX";
    if (!mkdtemp(&templ[0]))
      error = "cannot create a folder for the launcher's reports (" + templ + "): " + std::strerror(errno);
    else
      report_dir = templ;
    std::vector<std::string> pre = {report_dir};
    if (!request.source.empty()) pre.insert(pre.end(), {"--source", request.source});
    pre.insert(pre.end(), {"--", resolved});
    args.insert(args.begin(), pre.begin(), pre.end());
    program = request.launcher;
  }
  share_error(error, local, root);
  if (!error.empty()) throw CouplingError(error);

  // Failures to start come back as error codes instead of aborting the whole job.
  MPI_Comm comm;
  MPI_Comm_dup(local, &comm);
  MPI_Comm_set_errhandler(comm, MPI_ERRORS_RETURN);

  std::vector<char *> argv;
  for (auto &a : args) argv.push_back(&a[0]);
  argv.push_back(nullptr);

  MPI_Comm inter = MPI_COMM_NULL;
  std::vector<int> codes(request.nprocs, MPI_SUCCESS);
  int rc;
  {
    // A solver rank that ends before it joins leaves MPI_Comm_spawn waiting for good: its report
    // ends the run at once instead, with its exit status and last lines.
    const std::string name = me == root ? resolved : request.command;
    std::function<std::string()> probe;
    if (me == root && !report_dir.empty())
      probe = [name, source = request.source] {
        const std::string ended = ended_solver();
        if (!ended.empty()) remove_reports();
        const std::string hint = source.empty() ? "\n(a solver that needs an environment, e.g. OpenFOAM's, gets it "
                                                  "from fix cfd/couple's keyword 'environment FILE')"
                                                : "\n(it was started after sourcing " + source +
                                                      ": is that the environment it needs? fix cfd/couple's keyword "
                                                      "'environment FILE' names it)";
        return ended.empty() ? ended : "the solver '" + name + "' ended before it joined the run: " + ended + hint;
      };
    Watchdog guard("starting the solver '" + name + "' (MPI_Comm_spawn)", request.start_timeout_s, probe);
    rc = MPI_Comm_spawn(me == root ? &program[0] : nullptr, me == root ? argv.data() : nullptr,
                        request.nprocs, MPI_INFO_NULL, root, comm, &inter, codes.data());
  }
  MPI_Comm_free(&comm);

  if (me == root) {
    int failed = 0;
    for (int c : codes) failed += (c != MPI_SUCCESS);
    if (rc != MPI_SUCCESS || failed) {
      char text[MPI_MAX_ERROR_STRING];
      int len = 0;
      MPI_Error_string(rc != MPI_SUCCESS ? rc : MPI_ERR_SPAWN, text, &len);
      error = "could not start '" + resolved + "' on " + std::to_string(request.nprocs) +
              " rank(s): " + std::string(text, len);
    }
  }
  share_error(error, local, root);
  if (!error.empty()) throw CouplingError(error);
  return inter;
}

MPI_Comm parent_intercomm()
{
  MPI_Comm parent = MPI_COMM_NULL;
  MPI_Comm_get_parent(&parent);
  if (parent == MPI_COMM_NULL)
    throw CouplingError("this program was not started by a jkrflow DEM run (no MPI parent): "
                        "it is spawned by LAMMPS's fix cfd/couple");
  return parent;
}

namespace {
// The processes of one side that run on this host: gathered to `local`'s root, sent to the peer's
// root, which watches them while it waits (watch_processes). Process IDs mean nothing on another
// host, so each entry carries its host name. Collective over `local`; only the roots talk.
constexpr int host_len = 64;
void exchange_processes(MPI_Comm inter, MPI_Comm local, double timeout_s, std::string &error)
{
  int me, nlocal;
  MPI_Comm_rank(local, &me);
  MPI_Comm_size(local, &nlocal);
  char host[host_len] = {0};
  gethostname(host, host_len - 1);
  const long pid = long(getpid());
  std::vector<long> pids(me == 0 ? nlocal : 0);
  std::vector<char> hosts(me == 0 ? std::size_t(nlocal) * host_len : 0);
  MPI_Gather(&pid, 1, MPI_LONG, pids.data(), 1, MPI_LONG, 0, local);
  MPI_Gather(host, host_len, MPI_CHAR, hosts.data(), host_len, MPI_CHAR, 0, local);
  if (me != 0 || !error.empty()) return;
  MPI_Request send[3], recv;
  int npeer = 0;
  MPI_Isend(&nlocal, 1, MPI_INT, 0, tag_processes, inter, &send[0]);
  MPI_Isend(pids.data(), nlocal, MPI_LONG, 0, tag_processes, inter, &send[1]);
  MPI_Isend(hosts.data(), nlocal * host_len, MPI_CHAR, 0, tag_processes, inter, &send[2]);
  MPI_Irecv(&npeer, 1, MPI_INT, 0, tag_processes, inter, &recv);
  if (!wait_for(recv, timeout_s)) {
    error = !peer_failure().empty() ? "just after the handshake, " + peer_failure()
                                    : "the peer sent no process list within " + format_seconds(timeout_s) +
                                          " s after the handshake";
    return;
  }
  std::vector<long> peer_pids(npeer);
  std::vector<char> peer_hosts(std::size_t(npeer) * host_len);
  MPI_Irecv(peer_pids.data(), npeer, MPI_LONG, 0, tag_processes, inter, &recv);
  const bool got_pids = wait_for(recv, timeout_s);
  MPI_Irecv(peer_hosts.data(), npeer * host_len, MPI_CHAR, 0, tag_processes, inter, &recv);
  if (!got_pids || !wait_for(recv, timeout_s)) {
    error = !peer_failure().empty() ? "just after the handshake, " + peer_failure()
                                    : "the peer's process list was cut short";
    return;
  }
  for (MPI_Request &r : send)
    if (!wait_for(r, timeout_s)) {
      error = "the peer did not take this side's process list within the timeout";
      return;
    }
  std::vector<long> same_host;
  for (int r = 0; r < npeer; r++)
    if (std::strncmp(host, &peer_hosts[std::size_t(r) * host_len], host_len - 1) == 0)
      same_host.push_back(peer_pids[r]);
  watch_processes(same_host);
}
}  // namespace

Hello handshake(MPI_Comm inter, MPI_Comm local, Role my_role, double timeout_s, std::int32_t my_version)
{
  int me, nlocal;
  MPI_Comm_rank(local, &me);
  MPI_Comm_size(local, &nlocal);

  Hello mine;
  mine.version = my_version;
  mine.role = static_cast<std::int32_t>(my_role);
  mine.nranks = nlocal;
  Hello peer;
  const int n = sizeof(Hello) / sizeof(std::int32_t);

  std::string error;
  if (me == 0) {
    // Both roots send first and then receive, so neither waits on the other to speak.
    MPI_Request send, recv;
    MPI_Isend(&mine, n, MPI_INT32_T, 0, tag_hello, inter, &send);
    MPI_Irecv(&peer, n, MPI_INT32_T, 0, tag_hello, inter, &recv);
    if (!wait_for(recv, timeout_s)) {
      error = !peer_failure().empty() ? "during the handshake, " + peer_failure()
                                      : "no answer from the peer within " + format_seconds(timeout_s) +
                                            " s during the handshake (did it start, or did it die?)";
    } else if (peer.magic != protocol_magic) {
      error = "the peer is not a jkrflow program (bad handshake magic)";
    } else if (peer.version != mine.version) {
      error = "protocol version mismatch: this " + std::string(role_name(mine.role)) + " speaks v" +
              std::to_string(mine.version) + ", the peer " + role_name(peer.role) + " speaks v" +
              std::to_string(peer.version) + " (build both from the same jkrflow)";
    } else if (peer.role == mine.role || (peer.role != 1 && peer.role != 2)) {
      error = std::string("unexpected peer role '") + role_name(peer.role) + "'";
    }
    if (!wait_for(send, error.empty() ? timeout_s : 1.0)) {
      if (error.empty()) error = "the peer did not take the handshake within the timeout";
    }
  }
  share_error(error, local, 0);
  if (!error.empty()) throw CouplingError(error);
  // From here on a peer process that ends is noticed within 0.1 s by every wait: the solver
  // shakes hands before it reads its case, so a broken case ends the run at once.
  exchange_processes(inter, local, timeout_s, error);
  share_error(error, local, 0);
  if (!error.empty()) throw CouplingError(error);
  MPI_Bcast(&peer, n, MPI_INT32_T, 0, local);
  return peer;
}

void disconnect(MPI_Comm &inter, double timeout_s)
{
  if (inter != MPI_COMM_NULL) {
    Watchdog guard("disconnecting from the peer (MPI_Comm_disconnect)", timeout_s);
    MPI_Comm_disconnect(&inter);
  }
  inter = MPI_COMM_NULL;
  watched.clear();
  remove_reports();   // the solver has ended its side: its launchers' reports are not needed
}

}  // namespace coupler
}  // namespace jkrflow
