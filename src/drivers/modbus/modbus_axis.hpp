#pragma once
// hal::Axis for one drive on a Modbus bus. Every method only takes the
// mutex that guards the mailbox and the status snapshot (never held during
// bus work), so the control cycle never waits on the line.

#include <functional>
#include <mutex>
#include <string>

#include "axis_requests.hpp"
#include "firetrack/drivers/modbus/modbus_config.hpp"
#include "firetrack/drivers/modbus/modbus_counters.hpp"
#include "firetrack/hal/axis.hpp"

namespace firetrack::drivers::modbus_detail {

class ModbusAxis final : public hal::Axis {
 public:
  // `wake` tells the bus thread that a request changed; `where` names the
  // drive in messages ("unit 1 on /dev/ttyUSB0"); `lost_after` is measured
  // on `clock`, which outlives the axis.
  ModbusAxis(const ModbusAxisConfig& config, std::string where, hal::Duration lost_after,
             const hal::Clock& clock, std::function<void()> wake);

  void enable() override;
  void disable() override;
  void move_to(double position_deg, double speed_dps) override;
  void halt() override;
  void reset_fault() override;
  // The last snapshot; communication_lost as well when the bus thread has
  // not had a good answer for lost_after, whatever it is stuck on.
  hal::AxisStatus status() const override;

  // For the bus thread.
  AxisRequests requests() const;
  // `motion` is the request the status was built against: a newer one
  // makes status() report the new target, not yet settled.
  void publish(const hal::AxisStatus& status, const MotionRequest& motion,
               hal::Timestamp last_good_poll, const ModbusRequestCounters& counters);
  ModbusRequestCounters counters() const;

 private:
  void set_motion(const MotionRequest& motion);

  const ModbusAxisConfig config_;
  const std::string where_;
  const hal::Duration lost_after_;
  const hal::Clock& clock_;
  const std::function<void()> wake_;

  mutable std::mutex mutex_;
  AxisRequests requests_;
  hal::AxisStatus status_;
  MotionRequest published_motion_;
  hal::Timestamp last_good_poll_;
  ModbusRequestCounters counters_;
};

}  // namespace firetrack::drivers::modbus_detail
