#pragma once
// Waits for a condition with a generous deadline, so that a test on a busy
// machine gets there when it can and a broken driver fails instead of
// hanging the suite.

#include <chrono>
#include <thread>

namespace firetrack::drivers::testing {

constexpr std::chrono::seconds kDeadline{5};

template <typename Condition>
bool wait_for(Condition condition, std::chrono::milliseconds deadline = kDeadline) {
  const auto give_up = std::chrono::steady_clock::now() + deadline;
  while (!condition()) {
    if (std::chrono::steady_clock::now() >= give_up) return condition();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace firetrack::drivers::testing
