// How a solver started by jkrflow-launch ended: the launcher writes one report file per solver
// rank when its solver exits; the DEM side reads it to name the cause (exit status, signal, the
// solver's last error lines) instead of waiting for a timeout. No MPI here: the launcher does not
// join the MPI job, only its child (the solver) does.
#pragma once

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace jkrflow {
namespace coupler {

struct LaunchReport {
  long pid = 0;                     // the solver's process ID
  int rank = -1;                    // its rank in the solver's MPI_COMM_WORLD (-1: not known)
  int status = -1;                  // exit status, or -1 when a signal ended it
  int signal = 0;                   // the signal that ended it (0: none)
  std::vector<std::string> lines;   // its last lines on stderr, oldest first
};

/// The file in `dir` for the solver rank `rank` (the launcher names it after the rank).
inline std::string launch_report_path(const std::string &dir, int rank)
{
  return dir + "/rank" + std::to_string(rank) + ".exit";
}

inline std::string format_launch_report(const LaunchReport &r)
{
  std::ostringstream out;
  out << "pid " << r.pid << "\nrank " << r.rank << "\nstatus " << r.status << "\nsignal " << r.signal << "\n---\n";
  for (const std::string &l : r.lines) out << l << "\n";
  return out.str();
}

/// Read a report; false if the file is missing or not (yet) complete.
inline bool read_launch_report(const std::string &path, LaunchReport &r)
{
  std::ifstream in(path);
  if (!in) return false;
  std::string key, line;
  if (!(in >> key >> r.pid) || key != "pid") return false;
  if (!(in >> key >> r.rank) || key != "rank") return false;
  if (!(in >> key >> r.status) || key != "status") return false;
  if (!(in >> key >> r.signal) || key != "signal") return false;
  std::getline(in, line);
  if (!std::getline(in, line) || line != "---") return false;
  r.lines.clear();
  while (std::getline(in, line)) r.lines.push_back(line);
  return true;
}

/// One sentence and the last lines: "exited with status 1" / "was killed by signal 11 (...)".
inline std::string describe_launch_report(const LaunchReport &r, std::size_t max_lines = 12)
{
  std::ostringstream out;
  if (r.signal != 0)
    out << "was ended by signal " << r.signal << " (" << strsignal(r.signal) << ")";
  else
    out << "exited with status " << r.status;
  std::size_t first = r.lines.size() > max_lines ? r.lines.size() - max_lines : 0;
  bool any = false;
  for (std::size_t k = first; k < r.lines.size(); k++) any = any || r.lines[k].find_first_not_of(" \t") != std::string::npos;
  if (!any) {
    out << " (nothing on its stderr)";
    return out.str();
  }
  out << "; its last lines on stderr:";
  for (std::size_t k = first; k < r.lines.size(); k++)
    if (r.lines[k].find_first_not_of(" \t") != std::string::npos) out << "\n    " << r.lines[k];
  return out.str();
}

}  // namespace coupler
}  // namespace jkrflow
