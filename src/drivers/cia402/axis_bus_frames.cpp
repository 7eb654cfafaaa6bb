// What the bus thread does with each frame it receives: heartbeats, EMCY,
// TPDO1 and the controller's error frames; anything malformed is counted.

#include <linux/can/error.h>
#include <spdlog/spdlog.h>

#include "axis_bus.hpp"
#include "text_and_time.hpp"

namespace firetrack::drivers {

void AxisBus::handle_frame(const can_frame& frame) {
  const hal::Timestamp now = clock_.now();
  if (frame.can_id & CAN_ERR_FLAG) {
    if (auto report = canopen::decode_error_frame(frame)) handle_bus_error(*report);
    return;
  }
  // CANopen uses 11-bit data frames; anything else is not this node's.
  if (frame.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) return;
  const canid_t id = frame.can_id & CAN_SFF_MASK;
  if (id == canopen::heartbeat_cob_id(node_)) {
    const auto state = canopen::decode_heartbeat(frame);
    if (!state) {
      note_malformed("a heartbeat of " + std::to_string(frame.len) + " bytes, first " +
                         hex_text(frame.len ? frame.data[0] : 0u, 2),
                     now);
      return;
    }
    last_heartbeat_at_ = now;
    if (!set_up_ || communication_fault_) return;
    const std::string node = "node " + std::to_string(config_.node_id);
    if (*state == canopen::NmtState::boot_up) {
      raise_communication_fault(node + " restarted (boot-up message)");
    } else if (*state != canopen::NmtState::operational && now - started_at_ > heartbeat_timeout_) {
      // Right after NMT start a heartbeat sent before it may still arrive.
      raise_communication_fault(node + " left operational: its heartbeat reports " +
                                std::string(canopen::nmt_state_name(*state)));
    }
  } else if (id == canopen::emcy_cob_id(node_)) {
    if (auto emergency = canopen::decode_emergency(frame)) {
      handle_emergency(*emergency, now);
    } else {
      note_malformed("an EMCY of " + std::to_string(frame.len) + " bytes (8 expected)", now);
    }
  } else if (id == canopen::tpdo1_cob_id(node_)) {
    handle_tpdo(frame, now);
  }
  // An SDO answer outside a transfer is a late one: ignored.
}

void AxisBus::handle_tpdo(const can_frame& frame, hal::Timestamp now) {
  if (frame.len != 6) {
    note_malformed("a TPDO1 of " + std::to_string(frame.len) +
                       " bytes (6 expected: statusword, position actual)",
                   now);
    return;
  }
  statusword_ = static_cast<std::uint16_t>(frame.data[0] | frame.data[1] << 8);
  const std::uint32_t position = static_cast<std::uint32_t>(frame.data[2]) |
                                 static_cast<std::uint32_t>(frame.data[3]) << 8 |
                                 static_cast<std::uint32_t>(frame.data[4]) << 16 |
                                 static_cast<std::uint32_t>(frame.data[5]) << 24;
  position_counts_ = static_cast<std::int32_t>(position);
  position_at_ = last_tpdo_at_ = now;
  velocity_.add(now, position_counts_ / config_.counts_per_deg);
}

void AxisBus::handle_emergency(const canopen::Emergency& emergency, hal::Timestamp now) {
  std::uint64_t suppressed = 0;
  if (emergency.error_code == 0) {
    last_emergency_.reset();
    if (emergency_log_.allow(now, suppressed)) {
      spdlog::info("{}: EMCY error reset{}", node_text(), suppressed_text(suppressed));
    }
    return;
  }
  last_emergency_ = emergency;
  if (emergency_log_.allow(now, suppressed)) {
    spdlog::warn("{}: {}{}", node_text(), canopen::describe(emergency),
                 suppressed_text(suppressed));
  }
}

void AxisBus::handle_bus_error(const canopen::BusErrorReport& report) {
  if (report.bus_off) {
    raise_communication_fault("CAN bus-off on " + config_.interface + " (" + report.description +
                              "): check the wiring, termination and bitrate");
  } else if (report.error_passive) {
    raise_communication_fault("CAN controller on " + config_.interface + ": " + report.description);
  } else if (report.recovered) {
    spdlog::info("{}: CAN controller: {}", node_text(), report.description);
  } else {
    spdlog::debug("{}: CAN controller: {}", node_text(), report.description);
  }
}

void AxisBus::note_malformed(const std::string& what, hal::Timestamp now) {
  ++malformed_frames_;
  std::uint64_t suppressed = 0;
  if (malformed_log_.allow(now, suppressed)) {
    spdlog::warn("{}: ignored {}{}", node_text(), what, suppressed_text(suppressed));
  }
}

}  // namespace firetrack::drivers
