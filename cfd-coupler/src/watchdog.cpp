#include "jkrflow/coupler/watchdog.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace jkrflow {
namespace coupler {

Watchdog::Watchdog(std::string what, double timeout_s, std::function<std::string()> probe)
{
  if (timeout_s <= 0.0 && !probe) return;
  thread_ = std::thread([this, what, timeout_s, probe] {
    using clock = std::chrono::steady_clock;
    const auto deadline = clock::now() + std::chrono::duration_cast<clock::duration>(
                                             std::chrono::duration<double>(timeout_s > 0.0 ? timeout_s : 1e9));
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      const auto next = probe ? std::min(deadline, clock::now() + std::chrono::milliseconds(100)) : deadline;
      if (cv_.wait_until(lock, next, [this] { return done_; })) return;
      if (clock::now() >= deadline) break;
      const std::string cause = probe();
      if (!cause.empty()) {
        std::fprintf(stderr, "cfd-coupler: ERROR: %s\n", cause.c_str());
        std::fflush(nullptr);   // every stream: LAMMPS's log file keeps its last lines
        std::_Exit(1);
      }
    }
    std::fprintf(stderr, "cfd-coupler: ERROR: %s did not finish within %g s; ending the run "
                         "(no MPI call can be cancelled, so a hang is turned into this error)\n",
                 what.c_str(), timeout_s);
    std::fflush(nullptr);
    // Not exit(): other threads may hold MPI; _Exit ends the process at once and the MPI launcher
    // then ends the job.
    std::_Exit(124);
  });
}

Watchdog::~Watchdog()
{
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  cv_.notify_one();
  thread_.join();
}

}  // namespace coupler
}  // namespace jkrflow
