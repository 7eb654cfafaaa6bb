#include "modbus_axis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "register_codec.hpp"

namespace firetrack::drivers::modbus_detail {

ModbusAxis::ModbusAxis(const ModbusAxisConfig& config, std::string where, hal::Duration lost_after,
                       const hal::Clock& clock, std::function<void()> wake)
    : config_(config),
      where_(std::move(where)),
      lost_after_(lost_after),
      clock_(clock),
      wake_(std::move(wake)),
      last_good_poll_(clock.now()) {}

void ModbusAxis::enable() {
  {
    std::lock_guard lock(mutex_);
    // Asked again while the drive does not report enabled (after a fault
    // reset, say): the enable sequence goes out again.
    if (requests_.enabled && status_.enabled) return;
    requests_.enabled = true;
    ++requests_.power_generation;
  }
  wake_();
}

void ModbusAxis::disable() {
  {
    std::lock_guard lock(mutex_);
    if (!requests_.enabled && !status_.enabled && requests_.power_generation > 0) return;
    requests_.enabled = false;
    ++requests_.power_generation;
    // Enabled again later, the axis holds rather than resuming an old move.
    requests_.motion = MotionRequest{};
  }
  wake_();
}

void ModbusAxis::set_motion(const MotionRequest& motion) {
  {
    std::lock_guard lock(mutex_);
    // As in the simulator, a disabled axis drops motion commands.
    if (!requests_.enabled || requests_.motion == motion) return;
    requests_.motion = motion;
  }
  wake_();
}

void ModbusAxis::move_to(double position_deg, double speed_dps) {
  if (!std::isfinite(position_deg) || !std::isfinite(speed_dps)) return;  // nothing sane to do
  MotionRequest motion;
  motion.kind = MotionRequest::Kind::move;
  motion.target_deg = std::clamp(position_deg, config_.travel_min_deg, config_.travel_max_deg);
  motion.target_counts = degrees_to_counts(motion.target_deg, config_.counts_per_deg);
  motion.speed_units = speed_to_units(std::min(std::abs(speed_dps), config_.max_speed_dps),
                                      config_.speed_units_per_dps, config_.speed_words);
  set_motion(motion);
}

void ModbusAxis::halt() { set_motion(MotionRequest{}); }

void ModbusAxis::reset_fault() {
  {
    std::lock_guard lock(mutex_);
    ++requests_.fault_reset_generation;
  }
  wake_();
}

hal::AxisStatus ModbusAxis::status() const {
  hal::AxisStatus status;
  hal::Timestamp last_good;
  {
    std::lock_guard lock(mutex_);
    status = status_;
    last_good = last_good_poll_;
    if (requests_.motion != published_motion_) {
      const bool move = requests_.motion.kind == MotionRequest::Kind::move;
      status.target_deg = move ? requests_.motion.target_deg : status.position_deg;
      status.settled = false;
    }
  }
  const hal::Duration silent = clock_.now() - last_good;
  if (status.fault != hal::AxisFault::communication_lost && silent >= lost_after_) {
    char detail[64];
    std::snprintf(detail, sizeof detail, ": no good answer for %.2f s", hal::seconds(silent));
    status.fault = hal::AxisFault::communication_lost;
    status.fault_detail = where_ + detail;
    status.settled = false;
  }
  return status;
}

AxisRequests ModbusAxis::requests() const {
  std::lock_guard lock(mutex_);
  return requests_;
}

void ModbusAxis::publish(const hal::AxisStatus& status, const MotionRequest& motion,
                         hal::Timestamp last_good_poll, const ModbusRequestCounters& counters) {
  std::lock_guard lock(mutex_);
  status_ = status;
  published_motion_ = motion;
  last_good_poll_ = last_good_poll;
  counters_ = counters;
}

ModbusRequestCounters ModbusAxis::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

}  // namespace firetrack::drivers::modbus_detail
