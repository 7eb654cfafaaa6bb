#pragma once
// What the daemon could not do that does not stop the robot: set by the
// threads beside the loop, read by the loop each cycle and shown in BMS
// register 47 (docs/modbus.md). Lock-free: one atomic word of bits.

#include <atomic>
#include <cstdint>

namespace firetrack::app {

enum class DaemonWarning : std::uint16_t {
  aim_map_not_saved = 1U << 0,  // the last save of the aim map failed
};

class DaemonWarnings {
 public:
  void set(DaemonWarning warning, bool present) noexcept {
    const auto bit = static_cast<std::uint16_t>(warning);
    if (present) {
      bits_.fetch_or(bit, std::memory_order_relaxed);
    } else {
      bits_.fetch_and(static_cast<std::uint16_t>(~bit), std::memory_order_relaxed);
    }
  }
  std::uint16_t bits() const noexcept { return bits_.load(std::memory_order_relaxed); }
  bool present(DaemonWarning warning) const noexcept {
    return (bits() & static_cast<std::uint16_t>(warning)) != 0;
  }

 private:
  std::atomic<std::uint16_t> bits_{0};
};

}  // namespace firetrack::app
