#pragma once
// Talks to systemd (sd_notify(3)): READY=1 once the hardware is up, STATUS=
// with the supervisor's state, and WATCHDOG=1 only while the control loop
// makes progress, so that a hung loop is restarted. The control thread only
// bumps an atomic counter; the notifications go from a thread of their own.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "firetrack/control/supervisor_state.hpp"

namespace firetrack::app {

class SystemdNotifier {
 public:
  SystemdNotifier();
  ~SystemdNotifier();
  SystemdNotifier(const SystemdNotifier&) = delete;
  SystemdNotifier& operator=(const SystemdNotifier&) = delete;

  // The control thread, each cycle: lock-free.
  void progress(control::SupervisorState state) {
    cycles_.fetch_add(1, std::memory_order_relaxed);
    state_.store(static_cast<int>(state), std::memory_order_relaxed);
  }
  void ready();
  void stopping();

 private:
  void run();
  std::chrono::microseconds watchdog_{0};  // what systemd asked for (WATCHDOG_USEC); zero: none
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<int> state_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace firetrack::app
