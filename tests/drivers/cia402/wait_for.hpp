#pragma once
// Waits for a condition with a generous deadline, so that a busy machine
// only slows the tests down and a broken driver fails them instead of
// hanging the suite.

#include <chrono>
#include <thread>

namespace firetrack::drivers::cia402_sim {

template <typename Condition>
bool wait_for(Condition&& condition,
              std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return condition();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace firetrack::drivers::cia402_sim
