#include "firetrack/app/bms/bms_commands.hpp"

namespace firetrack::app::bms {
namespace {

constexpr std::uint64_t kReset = 1U << 0;
constexpr std::uint64_t kAcknowledge = 1U << 1;
constexpr std::uint64_t kMaintenanceOn = 1U << 2;
constexpr std::uint64_t kMaintenanceOff = 1U << 3;
constexpr std::uint64_t kStartTestShots = 1U << 4;
constexpr std::uint64_t kResetAimMap = 1U << 5;

// The pending bits after `code` is posted on top of `bits`.
std::uint64_t merged(std::uint64_t bits, CommandCode code) {
  switch (code) {
    case CommandCode::reset_fault:
      return bits | kReset;
    case CommandCode::acknowledge:
      return bits | kAcknowledge;
    case CommandCode::maintenance_on:
      return (bits & ~kMaintenanceOff) | kMaintenanceOn;
    case CommandCode::maintenance_off:
      return (bits & ~kMaintenanceOn) | kMaintenanceOff;
    case CommandCode::start_test_shots:
      return bits | kStartTestShots;
    case CommandCode::reset_aim_map:
      return bits | kResetAimMap;
    case CommandCode::none:
      break;
  }
  return bits;
}

}  // namespace

std::uint64_t BmsCommands::post(CommandCode code) noexcept {
  std::uint64_t word = word_.load(std::memory_order_relaxed);
  std::uint64_t next = 0;
  do {
    const std::uint64_t sequence = (word >> kRequestBits) + 1;
    next = (sequence << kRequestBits) | merged(word & kRequestMask, code);
  } while (!word_.compare_exchange_weak(word, next, std::memory_order_acq_rel,
                                        std::memory_order_relaxed));
  return next >> kRequestBits;
}

BmsRequests BmsCommands::take() noexcept {
  // Clears the requests and keeps the sequence, in one step, so that the
  // sequence delivered is exactly that of the last request taken.
  const std::uint64_t word = word_.fetch_and(~kRequestMask, std::memory_order_acq_rel);
  const std::uint64_t bits = word & kRequestMask;
  BmsRequests requests;
  if (bits == 0) return requests;
  requests.reset_fault = (bits & kReset) != 0;
  requests.acknowledge = (bits & kAcknowledge) != 0;
  if ((bits & kMaintenanceOn) != 0) requests.maintenance = true;
  if ((bits & kMaintenanceOff) != 0) requests.maintenance = false;
  requests.start_test_shots = (bits & kStartTestShots) != 0;
  requests.reset_aim_map = (bits & kResetAimMap) != 0;
  requests.sequence = word >> kRequestBits;
  delivered_.store(word >> kRequestBits, std::memory_order_release);
  return requests;
}

std::uint64_t BmsCommands::posted() const noexcept {
  return word_.load(std::memory_order_acquire) >> kRequestBits;
}

std::uint64_t BmsCommands::delivered() const noexcept {
  return delivered_.load(std::memory_order_acquire);
}

void BmsCommands::lapse(std::uint64_t sequence, CommandCode code) noexcept {
  lapsed_.store((sequence << kRequestBits) | static_cast<std::uint64_t>(code),
                std::memory_order_release);
}

bool BmsCommands::lapsed(std::uint64_t sequence, CommandCode code) const noexcept {
  return lapsed_.load(std::memory_order_acquire) ==
         ((sequence << kRequestBits) | static_cast<std::uint64_t>(code));
}

}  // namespace firetrack::app::bms
