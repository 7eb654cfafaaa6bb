#include "firetrack/drivers/cia402/power_state.hpp"

namespace firetrack::drivers::cia402 {

PowerState decode_power_state(std::uint16_t statusword) {
  // Bits 0-3, 5 and 6 (CiA 402 table 30); states told apart by 0x4F are
  // those where bit 5 (quick stop) carries no meaning.
  switch (statusword & 0x4F) {
    case 0x00:
      return PowerState::not_ready_to_switch_on;
    case 0x40:
      return PowerState::switch_on_disabled;
    case 0x0F:
      return PowerState::fault_reaction_active;
    case 0x08:
      return PowerState::fault;
    default:
      break;
  }
  switch (statusword & 0x6F) {
    case 0x21:
      return PowerState::ready_to_switch_on;
    case 0x23:
      return PowerState::switched_on;
    case 0x27:
      return PowerState::operation_enabled;
    case 0x07:
      return PowerState::quick_stop_active;
    default:
      return PowerState::unknown;
  }
}

std::string_view power_state_name(PowerState state) {
  switch (state) {
    case PowerState::not_ready_to_switch_on:
      return "not ready to switch on";
    case PowerState::switch_on_disabled:
      return "switch on disabled";
    case PowerState::ready_to_switch_on:
      return "ready to switch on";
    case PowerState::switched_on:
      return "switched on";
    case PowerState::operation_enabled:
      return "operation enabled";
    case PowerState::quick_stop_active:
      return "quick stop active";
    case PowerState::fault_reaction_active:
      return "fault reaction active";
    case PowerState::fault:
      return "fault";
    case PowerState::unknown:
      break;
  }
  return "unknown";
}

std::optional<PowerStep> next_power_step(PowerState state, bool want_enabled) {
  using S = PowerState;
  namespace cw = controlword;
  switch (state) {
    case S::not_ready_to_switch_on:
      // The drive leaves it on its own once its self-test is done.
      return PowerStep{cw::kDisableVoltage, S::switch_on_disabled};
    case S::switch_on_disabled:
      return PowerStep{cw::kShutdown, S::ready_to_switch_on};
    case S::ready_to_switch_on:
      if (!want_enabled) return std::nullopt;
      return PowerStep{cw::kSwitchOn, S::switched_on};
    case S::switched_on:
      if (!want_enabled) return PowerStep{cw::kShutdown, S::ready_to_switch_on};
      return PowerStep{cw::kEnableOperation, S::operation_enabled};
    case S::operation_enabled:
      if (!want_enabled) return PowerStep{cw::kShutdown, S::ready_to_switch_on};
      return std::nullopt;
    case S::quick_stop_active:
      return PowerStep{cw::kDisableVoltage, S::switch_on_disabled};
    case S::fault_reaction_active:
      return PowerStep{cw::kDisableVoltage, S::fault};
    case S::fault:
    case S::unknown:
      break;
  }
  return std::nullopt;
}

}  // namespace firetrack::drivers::cia402
