#pragma once
// Wakes a writer thread from any thread without ever blocking the one that
// signals: an eventfd, so that a signal given before the wait is not lost.
// (libstdc++'s semaphores spin with sched_yield before sleeping, which on a
// loaded machine hands the processor away for whole time slices.)

#include <chrono>

namespace firetrack::app::records::detail {

class Wakeup {
 public:
  Wakeup();
  ~Wakeup();
  Wakeup(const Wakeup&) = delete;
  Wakeup& operator=(const Wakeup&) = delete;

  // One system call that never blocks.
  void signal() noexcept;
  // Until signalled or `timeout` has passed; clears the signal.
  void wait_for(std::chrono::nanoseconds timeout) noexcept;

 private:
  int fd_ = -1;
};

}  // namespace firetrack::app::records::detail
