#include <linux/can/error.h>

#include <cstdio>

#include "firetrack/drivers/cia402/canopen.hpp"
#include "text_and_time.hpp"

namespace firetrack::drivers::canopen {

namespace {

can_frame data_frame(canid_t id, std::initializer_list<std::uint8_t> bytes) {
  can_frame frame{};
  frame.can_id = id;
  frame.len = static_cast<std::uint8_t>(bytes.size());
  std::size_t at = 0;
  for (std::uint8_t byte : bytes) frame.data[at++] = byte;
  return frame;
}

}  // namespace

std::vector<can_filter> master_filters(std::uint8_t node_id) {
  // 11-bit data frames only: the mask covers the EFF and RTR flags too.
  const canid_t mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
  return {{heartbeat_cob_id(node_id), mask},
          {emcy_cob_id(node_id), mask},
          {sdo_response_cob_id(node_id), mask},
          {tpdo1_cob_id(node_id), mask}};
}

can_frame nmt_frame(NmtCommand command, std::uint8_t node_id) {
  return data_frame(kNmtCobId, {static_cast<std::uint8_t>(command), node_id});
}

std::string_view nmt_state_name(NmtState state) {
  switch (state) {
    case NmtState::boot_up:
      return "boot-up";
    case NmtState::stopped:
      return "stopped";
    case NmtState::operational:
      return "operational";
    case NmtState::pre_operational:
      return "pre-operational";
  }
  return "unknown";
}

std::optional<NmtState> decode_heartbeat(const can_frame& frame) {
  if (frame.len != 1) return std::nullopt;
  // Bit 7 is the toggle bit of node guarding, never set in a heartbeat.
  switch (frame.data[0]) {
    case 0x00:
      return NmtState::boot_up;
    case 0x04:
      return NmtState::stopped;
    case 0x05:
      return NmtState::operational;
    case 0x7F:
      return NmtState::pre_operational;
    default:
      return std::nullopt;
  }
}

can_frame heartbeat_frame(std::uint8_t node_id, NmtState state) {
  return data_frame(heartbeat_cob_id(node_id), {static_cast<std::uint8_t>(state)});
}

std::optional<Emergency> decode_emergency(const can_frame& frame) {
  if (frame.len != 8) return std::nullopt;
  Emergency emergency;
  emergency.error_code = static_cast<std::uint16_t>(frame.data[0] | (frame.data[1] << 8));
  emergency.error_register = frame.data[2];
  for (std::size_t i = 0; i < emergency.manufacturer.size(); ++i) {
    emergency.manufacturer[i] = frame.data[3 + i];
  }
  return emergency;
}

can_frame emergency_frame(std::uint8_t node_id, const Emergency& emergency) {
  const auto& m = emergency.manufacturer;
  return data_frame(emcy_cob_id(node_id), {static_cast<std::uint8_t>(emergency.error_code & 0xFF),
                                           static_cast<std::uint8_t>(emergency.error_code >> 8),
                                           emergency.error_register, m[0], m[1], m[2], m[3], m[4]});
}

std::string describe(const Emergency& emergency) {
  std::string text = "EMCY " + hex_text(emergency.error_code, 4) + " (" +
                     std::string(emergency_code_text(emergency.error_code)) + "), error register " +
                     hex_text(emergency.error_register, 2);
  static constexpr const char* kRegisterBits[] = {"generic",     "current",       "voltage",
                                                  "temperature", "communication", "profile",
                                                  "reserved",    "manufacturer"};
  std::string bits;
  for (int bit = 0; bit < 8; ++bit) {
    if (emergency.error_register & (1u << bit)) {
      bits += bits.empty() ? "" : ", ";
      bits += kRegisterBits[bit];
    }
  }
  if (!bits.empty()) text += " (" + bits + ")";
  text += ", manufacturer data";
  for (std::uint8_t byte : emergency.manufacturer) {
    char two[4];
    std::snprintf(two, sizeof two, " %02X", byte);
    text += two;
  }
  return text;
}

std::optional<BusErrorReport> decode_error_frame(const can_frame& frame) {
  if (!(frame.can_id & CAN_ERR_FLAG)) return std::nullopt;
  BusErrorReport report;
  const canid_t classes = frame.can_id & CAN_ERR_MASK;
  const std::uint8_t controller = frame.len > 1 ? frame.data[1] : 0;
  auto note = [&report](const char* what) {
    report.description += report.description.empty() ? "" : ", ";
    report.description += what;
  };
  if (classes & CAN_ERR_BUSOFF) {
    report.bus_off = true;
    note("bus-off");
  }
  if (classes & CAN_ERR_CRTL) {
    if (controller & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
      report.error_passive = true;
      note(controller & CAN_ERR_CRTL_TX_PASSIVE ? "error-passive (transmit errors)"
                                                : "error-passive (receive errors)");
    }
    if (controller & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
      note("error warning level reached");
    }
    if (controller & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) {
      note("controller buffer overflow");
    }
    if (controller & CAN_ERR_CRTL_ACTIVE) {
      report.recovered = true;
      note("error-active again");
    }
  }
  if (classes & CAN_ERR_RESTARTED) {
    report.recovered = true;
    note("controller restarted");
  }
  if (classes & CAN_ERR_TX_TIMEOUT) note("transmit timeout");
  if (classes & CAN_ERR_ACK) note("no acknowledge (no other node on the bus?)");
  if (classes & CAN_ERR_PROT) note("protocol violation");
  if (classes & CAN_ERR_BUSERROR) note("bus error");
  if (report.description.empty()) note("unspecified controller error");
  return report;
}

}  // namespace firetrack::drivers::canopen
