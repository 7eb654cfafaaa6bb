#pragma once
// Commands from the BMS to the control thread, without locks: the server
// thread posts, the control thread takes what was asked once per cycle.
// Both sides are a single atomic operation on one 64-bit word (pending
// requests in the low bits, the last posted command's sequence above), so
// neither ever waits for the other. Requests of the same kind posted
// between two takes merge: a reset asked twice is one reset; maintenance
// on then off is off (the last one wins).

#include <atomic>
#include <cstdint>
#include <optional>

#include "firetrack/app/bms/status_snapshot.hpp"

namespace firetrack::app::bms {

// What the BMS asked for since the last take().
struct BmsRequests {
  bool reset_fault = false;
  std::optional<bool> maintenance;  // on (true) or off (false)
  bool acknowledge = false;
  bool start_test_shots = false;
  bool reset_aim_map = false;
  // The sequence number of the last command these include.
  std::uint64_t sequence = 0;

  bool any() const {
    return reset_fault || maintenance.has_value() || acknowledge || start_test_shots ||
           reset_aim_map;
  }
};

class BmsCommands {
 public:
  // From the server thread: a command that passed every check. Returns its
  // sequence number (from 1). `code` must not be CommandCode::none.
  std::uint64_t post(CommandCode code) noexcept;

  // From the control thread, each cycle: everything posted since the last
  // take, which is then delivered. Wait-free.
  BmsRequests take() noexcept;

  // The sequence number of the last command posted, and of the last one
  // delivered by take() (0: none yet).
  std::uint64_t posted() const noexcept;
  std::uint64_t delivered() const noexcept;

  // From the control thread: the command `code` taken with `sequence` could
  // not act. Only the last command posted is shown, so only a lapse of that
  // one shows: lapsed() asks about exactly that pair.
  void lapse(std::uint64_t sequence, CommandCode code) noexcept;
  bool lapsed(std::uint64_t sequence, CommandCode code) const noexcept;

 private:
  static constexpr int kRequestBits = 8;
  static constexpr std::uint64_t kRequestMask = (std::uint64_t{1} << kRequestBits) - 1;

  std::atomic<std::uint64_t> word_{0};  // sequence << 8 | request bits
  std::atomic<std::uint64_t> delivered_{0};
  std::atomic<std::uint64_t> lapsed_{0};  // sequence << 8 | code
};

}  // namespace firetrack::app::bms
