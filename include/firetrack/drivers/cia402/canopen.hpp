#pragma once
// CANopen (CiA 301) frames a CiA 402 master needs besides SDO: the COB-IDs
// of one node, NMT commands, heartbeats, emergency (EMCY) messages, and the
// SocketCAN error frames that tell of bus-off and error-passive.

#include <linux/can.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace firetrack::drivers::canopen {

// The predefined connection set: function code + node id.
constexpr canid_t kNmtCobId = 0x000;
constexpr canid_t emcy_cob_id(std::uint8_t node_id) { return 0x080u + node_id; }
constexpr canid_t tpdo1_cob_id(std::uint8_t node_id) { return 0x180u + node_id; }
constexpr canid_t rpdo1_cob_id(std::uint8_t node_id) { return 0x200u + node_id; }
constexpr canid_t sdo_response_cob_id(std::uint8_t node_id) { return 0x580u + node_id; }
constexpr canid_t sdo_request_cob_id(std::uint8_t node_id) { return 0x600u + node_id; }
constexpr canid_t heartbeat_cob_id(std::uint8_t node_id) { return 0x700u + node_id; }

// The frames the master of `node_id` listens to (heartbeat, EMCY, SDO
// response, TPDO1), as SocketCAN receive filters on 11-bit data frames.
std::vector<can_filter> master_filters(std::uint8_t node_id);

enum class NmtCommand : std::uint8_t {
  start = 0x01,
  stop = 0x02,
  enter_pre_operational = 0x80,
  reset_node = 0x81,
  reset_communication = 0x82,
};
can_frame nmt_frame(NmtCommand command, std::uint8_t node_id);

enum class NmtState : std::uint8_t {
  boot_up = 0x00,
  stopped = 0x04,
  operational = 0x05,
  pre_operational = 0x7F,
};
std::string_view nmt_state_name(NmtState state);
// The state a heartbeat reports; nullopt for a frame of the wrong length
// or an unknown state byte.
std::optional<NmtState> decode_heartbeat(const can_frame& frame);
can_frame heartbeat_frame(std::uint8_t node_id, NmtState state);

struct Emergency {
  std::uint16_t error_code = 0;  // 0x0000: error reset (the fault has gone)
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, 5> manufacturer{};
};
// nullopt for a frame that is not 8 bytes long.
std::optional<Emergency> decode_emergency(const can_frame& frame);
can_frame emergency_frame(std::uint8_t node_id, const Emergency& emergency);
// The class of an emergency error code (CiA 301 and 402), e.g.
// "continuous over-current" or "voltage".
std::string_view emergency_code_text(std::uint16_t error_code);
// "EMCY 0x2310 (continuous over-current), error register 0x03 (generic,
// current), manufacturer data 01 02 03 04 05"
std::string describe(const Emergency& emergency);

// What an error frame (CAN_ERR_FLAG) says about the bus.
struct BusErrorReport {
  bool bus_off = false;
  bool error_passive = false;  // the controller stopped sending error flags
  bool recovered = false;      // error-active again, or restarted after bus-off
  std::string description;     // every condition the frame names
};
// nullopt for a frame that is not an error frame.
std::optional<BusErrorReport> decode_error_frame(const can_frame& frame);

}  // namespace firetrack::drivers::canopen
