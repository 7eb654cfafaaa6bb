#pragma once
// The bus thread of one Cia402Axis: owns the transport, runs the set-up,
// the power state machine and the set-point handshake, watches heartbeat,
// TPDO1 and the bus, and publishes the status snapshot.

#include <cstdint>
#include <optional>
#include <string>

#include "axis_shared.hpp"
#include "drive_setup.hpp"
#include "firetrack/common/log_throttle.hpp"
#include "firetrack/drivers/cia402/can_transport.hpp"
#include "firetrack/drivers/cia402/canopen.hpp"
#include "firetrack/drivers/cia402/cia402_config.hpp"
#include "firetrack/drivers/cia402/power_state.hpp"
#include "firetrack/drivers/cia402/profile_position.hpp"
#include "firetrack/drivers/cia402/sdo_client.hpp"
#include "velocity_estimator.hpp"

namespace firetrack::drivers {

class AxisBus {
 public:
  // `clock` outlives this; every deadline and time stamp is on it.
  AxisBus(const Cia402AxisConfig& config, CanTransport& transport, AxisShared& shared,
          const hal::Clock& clock);
  // Until AxisShared::stop; then halts and shuts the drive down.
  void run();

 private:
  enum class ResetPhase { none, low, high };

  bool stop_requested() const;
  void cycle(hal::Timestamp now);
  void take_requests(const AxisCommands& commands);
  void set_up(hal::Timestamp now);
  void handle_frame(const can_frame& frame);
  void handle_bus_error(const canopen::BusErrorReport& report);
  void handle_emergency(const canopen::Emergency& emergency, hal::Timestamp now);
  void handle_tpdo(const can_frame& frame, hal::Timestamp now);
  void check_deadlines(hal::Timestamp now);
  std::uint16_t power_controlword(cia402::PowerState state, bool want_enabled, hal::Timestamp now);
  void take_motion(const AxisCommands& commands, cia402::PowerState state, bool operating);
  bool ensure_profile_velocity();
  void read_fault_code();
  void send_rpdo(std::uint16_t controlword, std::int32_t target_counts, hal::Timestamp now);
  void publish(cia402::PowerState state);
  void shut_down();

  void raise_communication_fault(const std::string& detail);
  void raise_drive_fault(const std::string& detail);
  void note_malformed(const std::string& what, hal::Timestamp now);
  std::string drive_fault_detail() const;
  std::int32_t to_position_counts(double position_deg) const;
  std::string node_text() const;
  static std::string suppressed_text(std::uint64_t suppressed) {
    return suppressed ? " (" + std::to_string(suppressed) + " more since the last report)" : "";
  }

  const Cia402AxisConfig config_;
  CanTransport& transport_;
  AxisShared& shared_;
  const hal::Clock& clock_;
  const std::uint8_t node_;
  const hal::Duration period_;
  const hal::Duration transition_timeout_;
  const hal::Duration heartbeat_timeout_;
  canopen::SdoClient sdo_;
  cia402::ProfilePositionMotion motion_;
  VelocityEstimator velocity_;

  // Set-up and faults. A communication fault ends the set-up's validity: its
  // reset runs the set-up again. A latched drive fault (a transition or
  // handshake that timed out, a refused value) is cleared by reset or enable.
  bool set_up_ = false;
  bool setup_wanted_ = true;
  std::string setup_error_;
  DriveIdentity identity_;
  std::optional<hal::AxisFault> setup_fault_;
  std::optional<std::string> communication_fault_;
  std::optional<std::string> latched_drive_fault_;

  // What the drive last told.
  std::uint16_t statusword_ = 0;
  std::int32_t position_counts_ = 0;
  hal::Timestamp position_at_{};
  hal::Timestamp started_at_{};
  hal::Timestamp last_heartbeat_at_{};
  hal::Timestamp last_tpdo_at_{};
  std::optional<canopen::Emergency> last_emergency_;
  std::optional<std::uint16_t> fault_code_;  // 0x603F, read once per fault
  bool fault_code_read_ = false;

  // The power state machine: one transition at a time, each with a deadline.
  std::optional<cia402::PowerStep> pending_step_;
  cia402::PowerState step_from_ = cia402::PowerState::unknown;
  hal::Timestamp step_deadline_{};
  bool in_fault_ = false;
  bool reset_pending_ = false;  // reset_fault() asked for a fault reset
  ResetPhase reset_phase_ = ResetPhase::none;
  hal::Timestamp reset_deadline_{};
  bool reset_failed_ = false;
  bool was_operating_ = false;
  std::uint32_t written_profile_velocity_ = 0;

  std::uint64_t seen_reset_requests_ = 0;
  std::uint64_t seen_motion_sequence_ = 0;

  std::uint64_t malformed_frames_ = 0;
  LogThrottle malformed_log_{std::chrono::seconds(5)};
  LogThrottle send_log_{std::chrono::seconds(5)};
  LogThrottle emergency_log_{std::chrono::seconds(1)};
};

}  // namespace firetrack::drivers
