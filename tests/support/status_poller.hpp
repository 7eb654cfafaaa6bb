#pragma once
// A BMS client for the tools that load or soak firetrackd: polls the whole
// status block (input registers 0 to status_count - 1) at a fixed rate
// until told to stop, reconnecting after any failure.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <span>

namespace firetrack::testing_support {

// The status registers firetrackd has (docs/modbus.md: status_count).
inline constexpr int kBmsStatusRegisters = 46;

struct StatusPolls {
  std::atomic<std::uint64_t> requests{0};
  std::atomic<std::uint64_t> answered{0};
  std::atomic<std::uint64_t> failed{0};
};

// Polls 127.0.0.1:`port` every `period` until `stop`, counting in `polls`;
// each answered block goes to `on_answer` (on the polling thread) if given.
void poll_status_block(int port, std::chrono::nanoseconds period, const std::atomic<bool>& stop,
                       StatusPolls& polls,
                       const std::function<void(std::span<const std::uint16_t>)>& on_answer = {});

}  // namespace firetrack::testing_support
