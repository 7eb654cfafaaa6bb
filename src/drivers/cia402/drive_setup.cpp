#include "drive_setup.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "firetrack/drivers/cia402/canopen.hpp"
#include "text_and_time.hpp"

namespace firetrack::drivers {

namespace {

using canopen::SdoError;
using canopen::SdoResult;

constexpr std::uint32_t kPdoInvalid = 0x80000000u;
// Mapping entries: index << 16 | subindex << 8 | length in bits.
constexpr std::uint32_t kMapControlword = 0x60400010;
constexpr std::uint32_t kMapTargetPosition = 0x607A0020;
constexpr std::uint32_t kMapStatusword = 0x60410010;
constexpr std::uint32_t kMapPositionActual = 0x60640020;
constexpr std::uint8_t kAsynchronous = 255;  // event-driven (manufacturer specific trigger)
constexpr std::int8_t kProfilePositionMode = 1;

// One step after another; the first failure is kept and ends the sequence.
class Sequence {
 public:
  Sequence(canopen::SdoClient& sdo, int node_id, const std::function<bool()>& stop_requested)
      : sdo_(sdo), node_id_(node_id), stop_requested_(stop_requested) {}

  bool ok() const { return !failure_; }
  SetupFailure failure() const { return *failure_; }

  template <typename Integer>
  void write(std::uint16_t index, std::uint8_t subindex, Integer value, const char* what) {
    if (!proceed()) return;
    if (SdoResult result = sdo_.write<Integer>(index, subindex, value)) {
      fail_sdo(std::string("writing ") + what + " = " + std::to_string(value), *result);
    }
  }

  template <typename Integer>
  Integer read(std::uint16_t index, std::uint8_t subindex, const char* what) {
    if (!proceed()) return 0;
    auto value = sdo_.read<Integer>(index, subindex);
    if (!value) {
      fail_sdo(std::string("reading ") + what, value.error());
      return 0;
    }
    return value.value();
  }

  // A value that must be what the driver expects (preconfigured mapping).
  void expect(std::uint16_t index, std::uint8_t subindex, std::uint32_t wanted, std::uint32_t mask,
              const char* what) {
    const auto value = read<std::uint32_t>(index, subindex, what);
    if (ok() && (value & mask) != wanted) {
      fail(hal::AxisFault::drive_fault, std::string(what) + " is " + hex_text(value, 8) +
                                            ", expected " + hex_text(wanted, 8) +
                                            " (set pdo_mapping = \"write\"?)");
    }
  }

  void fail(hal::AxisFault fault, const std::string& message) {
    if (!failure_) {
      failure_ = SetupFailure{fault, "set-up of node " + std::to_string(node_id_) + ": " + message};
    }
  }

  bool proceed() {
    if (failure_) return false;
    if (stop_requested_()) {
      fail(hal::AxisFault::communication_lost, "stopped");
      return false;
    }
    return true;
  }

 private:
  void fail_sdo(const std::string& step, const SdoError& error) {
    // A node that does not answer is lost; one that answers "no" is misconfigured.
    const hal::AxisFault fault =
        error.kind == SdoError::Kind::aborted || error.kind == SdoError::Kind::protocol
            ? hal::AxisFault::drive_fault
            : hal::AxisFault::communication_lost;
    fail(fault, step + ": " + error.message);
  }

  canopen::SdoClient& sdo_;
  int node_id_;
  const std::function<bool()>& stop_requested_;
  std::optional<SetupFailure> failure_;
};

void write_pdo_mapping(Sequence& steps, const Cia402AxisConfig& config) {
  const auto node = static_cast<std::uint8_t>(config.node_id);
  const std::uint32_t rpdo = canopen::rpdo1_cob_id(node);
  const std::uint32_t tpdo = canopen::tpdo1_cob_id(node);
  // CiA 301: a PDO is mapped while invalid, with its entry count at zero.
  steps.write<std::uint32_t>(0x1400, 1, kPdoInvalid | rpdo, "RPDO1 COB-ID (disable)");
  steps.write<std::uint8_t>(0x1600, 0, 0, "RPDO1 mapping count");
  steps.write<std::uint32_t>(0x1600, 1, kMapControlword, "RPDO1 entry 1 (controlword)");
  steps.write<std::uint32_t>(0x1600, 2, kMapTargetPosition, "RPDO1 entry 2 (target position)");
  steps.write<std::uint8_t>(0x1600, 0, 2, "RPDO1 mapping count");
  steps.write<std::uint8_t>(0x1400, 2, kAsynchronous, "RPDO1 transmission type");
  steps.write<std::uint32_t>(0x1400, 1, rpdo, "RPDO1 COB-ID (enable)");

  steps.write<std::uint32_t>(0x1800, 1, kPdoInvalid | tpdo, "TPDO1 COB-ID (disable)");
  steps.write<std::uint8_t>(0x1A00, 0, 0, "TPDO1 mapping count");
  steps.write<std::uint32_t>(0x1A00, 1, kMapStatusword, "TPDO1 entry 1 (statusword)");
  steps.write<std::uint32_t>(0x1A00, 2, kMapPositionActual, "TPDO1 entry 2 (position actual)");
  steps.write<std::uint8_t>(0x1A00, 0, 2, "TPDO1 mapping count");
  steps.write<std::uint8_t>(0x1800, 2, kAsynchronous, "TPDO1 transmission type");
  // Inhibit time in 100 us.
  steps.write<std::uint16_t>(
      0x1800, 3, static_cast<std::uint16_t>(std::lround(config.tpdo_inhibit_time_ms * 10)),
      "TPDO1 inhibit time");
  steps.write<std::uint16_t>(0x1800, 5, static_cast<std::uint16_t>(config.tpdo_event_timer_ms),
                             "TPDO1 event timer");
  steps.write<std::uint32_t>(0x1800, 1, tpdo, "TPDO1 COB-ID (enable)");
}

void check_pdo_mapping(Sequence& steps, const Cia402AxisConfig& config) {
  const auto node = static_cast<std::uint8_t>(config.node_id);
  // COB-ID: bit 31 (invalid) must be clear, the 11-bit id ours.
  const std::uint32_t cob_mask = kPdoInvalid | CAN_SFF_MASK;
  steps.expect(0x1400, 1, canopen::rpdo1_cob_id(node), cob_mask, "RPDO1 COB-ID 0x1400:01");
  const auto rpdo_count = steps.read<std::uint8_t>(0x1600, 0, "RPDO1 mapping count 0x1600:00");
  if (steps.ok() && rpdo_count != 2) {
    steps.fail(hal::AxisFault::drive_fault,
               "RPDO1 maps " + std::to_string(rpdo_count) +
                   " objects, expected 2 (set pdo_mapping = \"write\"?)");
  }
  steps.expect(0x1600, 1, kMapControlword, ~0u, "RPDO1 entry 0x1600:01");
  steps.expect(0x1600, 2, kMapTargetPosition, ~0u, "RPDO1 entry 0x1600:02");
  steps.expect(0x1800, 1, canopen::tpdo1_cob_id(node), cob_mask, "TPDO1 COB-ID 0x1800:01");
  const auto tpdo_count = steps.read<std::uint8_t>(0x1A00, 0, "TPDO1 mapping count 0x1A00:00");
  if (steps.ok() && tpdo_count != 2) {
    steps.fail(hal::AxisFault::drive_fault,
               "TPDO1 maps " + std::to_string(tpdo_count) +
                   " objects, expected 2 (set pdo_mapping = \"write\"?)");
  }
  steps.expect(0x1A00, 1, kMapStatusword, ~0u, "TPDO1 entry 0x1A00:01");
  steps.expect(0x1A00, 2, kMapPositionActual, ~0u, "TPDO1 entry 0x1A00:02");
  // A missing TPDO1 is a lost drive: it must come on its own, and often enough.
  const auto type = steps.read<std::uint8_t>(0x1800, 2, "TPDO1 transmission type 0x1800:02");
  if (steps.ok() && type < 254) {
    steps.fail(hal::AxisFault::drive_fault, "TPDO1 transmission type is " + std::to_string(type) +
                                                ", expected 254 or 255 (event-driven; the driver "
                                                "sends no SYNC)");
  }
  const auto timer_ms = steps.read<std::uint16_t>(0x1800, 5, "TPDO1 event timer 0x1800:05");
  const double limit_ms = config.heartbeat_period_ms * config.heartbeat_timeout_factor / 2.0;
  if (steps.ok() && (timer_ms == 0 || timer_ms > limit_ms)) {
    steps.fail(hal::AxisFault::drive_fault,
               "TPDO1 event timer is " + std::to_string(timer_ms) + " ms, expected 1 to " +
                   std::to_string(static_cast<int>(limit_ms)) +
                   " ms (half of heartbeat_period_ms x heartbeat_timeout_factor)");
  }
}

}  // namespace

std::uint32_t to_counts(double value_deg, double counts_per_deg) {
  const double counts = std::round(std::abs(value_deg) * counts_per_deg);
  constexpr double kMax = std::numeric_limits<std::uint32_t>::max();
  if (!(counts >= 1.0)) return 1;
  return counts >= kMax ? std::numeric_limits<std::uint32_t>::max()
                        : static_cast<std::uint32_t>(counts);
}

Expected<DriveIdentity, SetupFailure> set_up_drive(canopen::SdoClient& sdo, CanTransport& transport,
                                                   const Cia402AxisConfig& config,
                                                   const hal::Clock& clock,
                                                   const std::function<bool()>& stop_requested) {
  const auto node = static_cast<std::uint8_t>(config.node_id);
  Sequence steps(sdo, config.node_id, stop_requested);
  DriveIdentity identity;

  // PDO mapping may only change outside operational.
  if (!transport.send(canopen::nmt_frame(canopen::NmtCommand::enter_pre_operational, node))) {
    steps.fail(hal::AxisFault::communication_lost, "NMT pre-operational: " + transport.error());
  }
  identity.device_type = steps.read<std::uint32_t>(0x1000, 0, "device type 0x1000:00");
  if (steps.ok() && (identity.device_type & 0xFFFF) != 402) {
    spdlog::warn("cia402 node {}: device type {} does not name the CiA 402 profile", config.node_id,
                 hex_text(identity.device_type, 8));
  }
  if (steps.proceed()) {
    // Optional in CiA 301: a node without a name is fine, one that does not answer is not.
    auto name = sdo.read_string(0x1008, 0);
    if (name) {
      identity.device_name = name.value();
    } else if (name.error().kind != SdoError::Kind::aborted) {
      steps.fail(hal::AxisFault::communication_lost,
                 "reading device name 0x1008:00: " + name.error().message);
    }
  }
  steps.write<std::uint16_t>(0x1017, 0, static_cast<std::uint16_t>(config.heartbeat_period_ms),
                             "producer heartbeat time 0x1017:00");
  if (config.pdo_mapping == PdoMapping::write) {
    write_pdo_mapping(steps, config);
  } else {
    check_pdo_mapping(steps, config);
  }

  steps.write<std::int8_t>(0x6060, 0, kProfilePositionMode, "mode of operation 0x6060:00");
  const hal::Timestamp mode_deadline =
      clock.now() + std::chrono::milliseconds(config.state_transition_timeout_ms);
  for (;;) {
    const auto mode = steps.read<std::int8_t>(0x6061, 0, "mode of operation display 0x6061:00");
    if (!steps.ok() || mode == kProfilePositionMode) break;
    if (clock.now() > mode_deadline) {
      steps.fail(hal::AxisFault::drive_fault,
                 "the drive did not enter profile position mode: 0x6061 reads " +
                     std::to_string(mode) + " " +
                     std::to_string(config.state_transition_timeout_ms) +
                     " ms after writing 0x6060 = 1");
      break;
    }
    sdo.pump(std::chrono::milliseconds(10));
  }

  const double cpd = config.counts_per_deg;
  identity.profile_velocity = to_counts(config.max_speed_dps, cpd);
  steps.write<std::uint32_t>(0x6081, 0, identity.profile_velocity, "profile velocity 0x6081:00");
  steps.write<std::uint32_t>(0x6083, 0, to_counts(config.acceleration_dps2, cpd),
                             "profile acceleration 0x6083:00");
  steps.write<std::uint32_t>(0x6084, 0, to_counts(config.deceleration_dps2, cpd),
                             "profile deceleration 0x6084:00");
  steps.write<std::uint32_t>(0x6085, 0, to_counts(config.quick_stop_deceleration_dps2, cpd),
                             "quick stop deceleration 0x6085:00");
  steps.write<std::uint32_t>(0x6067, 0, to_counts(config.position_tolerance_deg, cpd),
                             "position window 0x6067:00");
  steps.write<std::uint16_t>(0x6068, 0, static_cast<std::uint16_t>(config.position_window_time_ms),
                             "position window time 0x6068:00");
  identity.position_counts = steps.read<std::int32_t>(0x6064, 0, "position actual 0x6064:00");
  identity.statusword = steps.read<std::uint16_t>(0x6041, 0, "statusword 0x6041:00");

  if (steps.proceed() && !transport.send(canopen::nmt_frame(canopen::NmtCommand::start, node))) {
    steps.fail(hal::AxisFault::communication_lost, "NMT start: " + transport.error());
  }
  if (!steps.ok()) return unexpected(steps.failure());
  return identity;
}

}  // namespace firetrack::drivers
