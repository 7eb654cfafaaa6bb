#pragma once
// One drive's share of a bus cycle, run by the bus thread: read the status
// word and the actual position (and the fault code when the fault bit is
// set), then write what the mailbox asks and the drive does not have yet
// (fault reset, enable or disable, the latest move or halt), and build the
// hal::AxisStatus from it. It remembers what it wrote, so that a command is
// written once, and again only after the drive lost it (disabled, faulted,
// reconnected).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "axis_health.hpp"
#include "axis_requests.hpp"
#include "firetrack/drivers/modbus/modbus_config.hpp"
#include "firetrack/drivers/modbus/modbus_counters.hpp"
#include "firetrack/hal/axis.hpp"
#include "modbus_link.hpp"

namespace firetrack::drivers::modbus_detail {

class AxisPoller {
 public:
  // Samples are stamped on `clock`, which outlives the poller.
  AxisPoller(const ModbusAxisConfig& config, const ModbusBusConfig& bus, std::string where,
             const hal::Clock& clock, hal::Timestamp started);

  // One poll; the first failure ends it. The snapshot keeps what was read.
  RequestResult poll(ModbusLink& link, const AxisRequests& requests);
  // The port was closed or reopened: nothing written is known to hold.
  void forget_written();

  // The health after a poll, a failure to connect, or a cycle without a
  // poll; returns the change, for the log.
  AxisHealth::Change record(const RequestResult& result, hal::Timestamp now);
  AxisHealth::Change record_unpolled(hal::Timestamp now);

  bool lost() const { return health_.lost(); }
  hal::Timestamp last_good_poll() const { return health_.last_good(); }
  // The snapshot, with communication_lost over everything while lost.
  hal::AxisStatus status(const AxisRequests& requests) const;
  const ModbusRequestCounters& counters() const { return counters_; }
  const std::string& where() const { return where_; }

 private:
  struct Sample {
    std::uint16_t status_word = 0;
    std::int32_t position_counts = 0;
    hal::Timestamp taken;
  };

  RequestResult read_sample(ModbusLink& link, Sample& sample);
  RequestResult read_fault_code(ModbusLink& link);
  void take_sample(const Sample& sample);
  RequestResult write_commands(ModbusLink& link, const AxisRequests& requests);
  RequestResult write_sequence(ModbusLink& link, const std::vector<std::uint16_t>& sequence);
  RequestResult write_motion(ModbusLink& link, const MotionRequest& motion);

  const ModbusAxisConfig config_;
  const std::string where_;
  const hal::Clock& clock_;
  AxisHealth health_;
  ModbusRequestCounters counters_;

  // What the drive last told us.
  bool have_sample_ = false;
  bool enabled_ = false;
  bool in_position_ = false;
  bool moving_ = false;
  bool limit_ = false;
  bool drive_faulted_ = false;
  std::optional<std::uint16_t> fault_code_;
  double position_deg_ = 0.0;
  double velocity_dps_ = 0.0;
  hal::Timestamp sampled_;

  // What we last wrote and the drive should still hold.
  std::uint64_t written_power_generation_ = 0;
  std::uint64_t written_fault_reset_generation_ = 0;
  std::optional<MotionRequest> written_motion_;
};

}  // namespace firetrack::drivers::modbus_detail
