#pragma once
// A Cia402Axis on one end of a socketpair, the simulated drive on the
// other; settings generous enough that a busy machine never trips a
// deadline the test did not mean to trip, and a clock that a test skips
// ahead over the deadline it does mean to trip (the simulated drive keeps
// real time).

#include <gtest/gtest.h>
#include <sys/socket.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "firetrack/drivers/cia402/cia402_axis.hpp"
#include "sim_drive.hpp"
#include "test_clocks.hpp"
#include "wait_for.hpp"

namespace firetrack::drivers::cia402_sim {

inline Cia402AxisConfig test_axis_config() {
  Cia402AxisConfig config;
  config.interface = "sim";
  config.node_id = 3;
  config.counts_per_deg = 1000.0;
  config.max_speed_dps = 90.0;
  config.acceleration_dps2 = 900.0;
  config.deceleration_dps2 = 900.0;
  config.quick_stop_deceleration_dps2 = 1800.0;
  config.position_tolerance_deg = 0.02;
  config.position_window_time_ms = 0;
  config.standstill_speed_dps = 0.5;
  config.heartbeat_period_ms = 50;
  config.heartbeat_timeout_factor = 20.0;  // 1 s
  config.sdo_timeout_ms = 500;
  config.state_transition_timeout_ms = 2000;
  config.tpdo_event_timer_ms = 20;
  config.tpdo_inhibit_time_ms = 1.0;
  config.cycle_period_ms = 5;
  return config;
}

// True where `wanted` appears in `seen` in this order (other values between).
inline bool in_order(const std::vector<std::uint16_t>& seen,
                     const std::vector<std::uint16_t>& wanted) {
  auto at = seen.begin();
  for (std::uint16_t value : wanted) {
    at = std::find(at, seen.end(), value);
    if (at == seen.end()) return false;
    ++at;
  }
  return true;
}

class Cia402AxisTest : public ::testing::Test {
 protected:
  void start(SimDriveOptions options = {}, Cia402AxisConfig config = test_axis_config(),
             const std::function<void(SimDrive&)>& before_axis = nullptr) {
    int fds[2];
    ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds), 0);
    options.node_id = static_cast<std::uint8_t>(config.node_id);
    drive = std::make_unique<SimDrive>(fds[1], options);
    if (before_axis) before_axis(*drive);
    axis_node_id = config.node_id;
    axis = std::make_unique<Cia402Axis>(config, CanTransport(fds[0]), clock);
  }
  void TearDown() override {
    axis.reset();  // first: its shutdown talks to the drive
    drive.reset();
  }

  void enable() {
    axis->enable();
    ASSERT_TRUE(wait_for([&] { return axis->status().enabled; }))
        << axis->status().fault_detail << " / " << axis->diagnostics().setup_error;
  }
  bool wait_settled_at(double position_deg) {
    return wait_for([&] {
      const hal::AxisStatus status = axis->status();
      return status.settled && std::abs(status.position_deg - position_deg) <= 0.02;
    });
  }
  bool wait_fault(hal::AxisFault fault) {
    return wait_for([&] { return axis->status().fault == fault; });
  }
  bool wait_detail(const std::string& part) {
    return wait_for([&] { return axis->status().fault_detail.find(part) != std::string::npos; });
  }
  // Waits until the axis has taken in every frame the drive sent so far:
  // frames arrive in order, and a marker sent after them (a heartbeat of two
  // bytes, which the axis counts as malformed) has arrived. A skip after
  // this cannot be undone by a frame stamped late.
  void wait_caught_up() {
    const std::uint64_t before = axis->diagnostics().malformed_frames;
    can_frame marker{};
    marker.can_id = canopen::heartbeat_cob_id(static_cast<std::uint8_t>(axis_node_id));
    marker.len = 2;
    marker.data[0] = 0x05;
    drive->send_frame(marker);
    ASSERT_TRUE(wait_for([&] { return axis->diagnostics().malformed_frames > before; }));
  }
  // The controlwords the drive has received include `controlword`.
  bool wait_controlword(std::uint16_t controlword) {
    return wait_for([&] {
      const std::vector<std::uint16_t> words = drive->state().controlwords;
      return std::find(words.begin(), words.end(), controlword) != words.end();
    });
  }

  testing_support::SkipAheadClock clock;  // outlives the axis
  int axis_node_id = 0;
  std::unique_ptr<SimDrive> drive;
  std::unique_ptr<Cia402Axis> axis;
};

}  // namespace firetrack::drivers::cia402_sim
