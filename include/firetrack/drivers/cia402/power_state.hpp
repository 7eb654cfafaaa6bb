#pragma once
// The CiA 402 power state machine as the master sees it: the state a
// statusword reports (decoded by the standard masks 0x4F and 0x6F), the
// controlword commands, and the one transition to request next on the way
// to "operation enabled" (enabled) or "ready to switch on" (disabled).

#include <cstdint>
#include <optional>
#include <string_view>

namespace firetrack::drivers::cia402 {

enum class PowerState {
  not_ready_to_switch_on,
  switch_on_disabled,
  ready_to_switch_on,
  switched_on,
  operation_enabled,
  quick_stop_active,
  fault_reaction_active,
  fault,
  unknown,  // a statusword matching no state
};

PowerState decode_power_state(std::uint16_t statusword);
std::string_view power_state_name(PowerState state);

namespace statusword {
constexpr std::uint16_t kFault = 1u << 3;
constexpr std::uint16_t kVoltageEnabled = 1u << 4;
constexpr std::uint16_t kWarning = 1u << 7;
constexpr std::uint16_t kRemote = 1u << 9;
constexpr std::uint16_t kTargetReached = 1u << 10;
constexpr std::uint16_t kInternalLimit = 1u << 11;
// Profile position mode: the drive took the new set-point.
constexpr std::uint16_t kSetpointAcknowledge = 1u << 12;
constexpr std::uint16_t kFollowingError = 1u << 13;
}  // namespace statusword

namespace controlword {
// Device control commands (bits 0 to 3 and 7).
constexpr std::uint16_t kDisableVoltage = 0x0000;
constexpr std::uint16_t kQuickStop = 0x0002;
constexpr std::uint16_t kShutdown = 0x0006;
constexpr std::uint16_t kSwitchOn = 0x0007;
constexpr std::uint16_t kEnableOperation = 0x000F;
constexpr std::uint16_t kFaultReset = 1u << 7;  // acts on its rising edge
// Profile position mode bits.
constexpr std::uint16_t kNewSetpoint = 1u << 4;
constexpr std::uint16_t kChangeSetImmediately = 1u << 5;
constexpr std::uint16_t kRelative = 1u << 6;
constexpr std::uint16_t kHalt = 1u << 8;
}  // namespace controlword

// One transition: the controlword that requests it and the state that
// shows it has happened.
struct PowerStep {
  std::uint16_t controlword = 0;
  PowerState expected = PowerState::unknown;
};

// The next transition from `state` toward operation enabled (`want_enabled`)
// or ready to switch on; nullopt where the drive is there already, or where
// only a fault reset (fault) or nothing (unknown) can move it.
std::optional<PowerStep> next_power_step(PowerState state, bool want_enabled);

}  // namespace firetrack::drivers::cia402
