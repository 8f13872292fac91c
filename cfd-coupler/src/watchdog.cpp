#include "jkrflow/coupler/watchdog.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace jkrflow {
namespace coupler {

Watchdog::Watchdog(std::string what, double timeout_s)
{
  if (timeout_s <= 0.0) return;
  thread_ = std::thread([this, what, timeout_s] {
    std::unique_lock<std::mutex> lock(mutex_);
    if (cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [this] { return done_; })) return;
    std::fprintf(stderr, "cfd-coupler: ERROR: %s did not finish within %g s; ending the run "
                         "(no MPI call can be cancelled, so a hang is turned into this error)\n",
                 what.c_str(), timeout_s);
    std::fflush(stderr);
    std::fflush(stdout);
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
