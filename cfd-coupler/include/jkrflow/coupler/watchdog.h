// A guard for the blocking MPI calls that have no timeout of their own (MPI_Comm_spawn,
// MPI_Comm_disconnect): if the call does not return in time, the process ends with a message that
// names it, so the launcher tears the job down. A hang is worse than an error. A probe, polled
// every 0.1 s while armed, ends the process early with the cause it names (e.g. the solver being
// started has already died).
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace jkrflow {
namespace coupler {

class Watchdog {
 public:
  /// Arm: `what` names the operation in the message; timeout_s <= 0 disarms.
  Watchdog(std::string what, double timeout_s, std::function<std::string()> probe = nullptr);
  /// Disarm: the guarded operation finished.
  ~Watchdog();
  Watchdog(const Watchdog &) = delete;
  Watchdog &operator=(const Watchdog &) = delete;

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace coupler
}  // namespace jkrflow
