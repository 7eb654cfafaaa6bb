// The edges of the fault matrix (docs/fault-matrix.md), where the simple
// rule needs a second sentence: a filter jammed mid-travel, and alarm chatter
// that ends in a real clearing or is slower than the debounce.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>

#include "fault_matrix_run.hpp"
#include "firetrack/app/config/config.hpp"
#include "firetrack/app/wiring/device_factory.hpp"
#include "firetrack/control/controller.hpp"
#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/sim_world.hpp"
#include "sim_bench.hpp"

namespace firetrack::hil {
namespace {

using control::SupervisorState;
using control::TransitionReason;

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

// The controller on the matrix's incident.
class Incident : public SimBench {
 public:
  explicit Incident(const std::function<void(sim::Scenario&)>& change = {},
                    const std::function<void(app::FiretrackConfig&)>& configure = {})
      : SimBench(loaded_config(configure), loaded_scenario(change)) {}

  std::optional<double> transition_at(TransitionReason reason, double after_s) const {
    for (const control::TransitionRecord& record : controller().transitions()) {
      const double at_s = hal::seconds(record.at.time_since_epoch());
      if (record.reason == reason && at_s > after_s) return at_s;
    }
    return std::nullopt;
  }

 private:
  static app::FiretrackConfig loaded_config(
      const std::function<void(app::FiretrackConfig&)>& configure) {
    app::FiretrackConfig loaded = app::load_config(kSource / "config" / "sim.toml");
    // The matrix's pans lie in the inner ring: swept first, as in the matrix,
    // whatever the shipped order.
    loaded.control.scan.order = control::ScanOrder::inner_first;
    if (configure) configure(loaded);
    return loaded;
  }
  static sim::Scenario loaded_scenario(const std::function<void(sim::Scenario&)>& change) {
    sim::Scenario loaded = sim::load_scenario(kSource / "scenarios" / "fault_matrix.toml");
    if (change) change(loaded);
    return loaded;
  }
};

sim::ScenarioFault fault_of(sim::FaultKind kind) {
  sim::ScenarioFault fault;
  fault.kind = kind;
  return fault;
}

// A jam while the filter travels leaves it between positions, which no
// sensor reports: it is a fault once the travel is overdue, filter_travel_s
// after the request, not within 200 ms of the jam. Until then no frame is
// trusted (the filter is not where a state wants it), so nothing is aimed.
TEST(FaultEdges, AFilterJammedMidTravelIsAFaultOnceTheTravelIsOverdue) {
  Incident incident;
  auto& filter = incident.world().devices().filter;
  ASSERT_TRUE(incident.step_until(
      [&] {
        return incident.controller().state() == SupervisorState::spray_track &&
               filter.status().requested != filter.status().position;
      },
      30.0));
  const double requested_s = incident.world().now_s();
  ASSERT_TRUE(incident.step_until(
      [&] { return filter.status().position == hal::FilterPosition::moving; }, 0.2));
  incident.world().inject(fault_of(sim::FaultKind::filter_stuck));
  ASSERT_TRUE(incident.step_until(
      [&] { return incident.controller().state() == SupervisorState::fault; }, 2.0));
  const auto fault_s =
      incident.transition_at(TransitionReason::filter_not_in_position, requested_s);
  ASSERT_TRUE(fault_s);
  const double travel_s = incident.config().control.faults.filter_travel_s;
  const double cycle_s = 1.0 / incident.config().control.frame_rate_hz;
  EXPECT_GE(*fault_s - requested_s, travel_s);
  EXPECT_LE(*fault_s - requested_s, travel_s + cycle_s + 0.01);
  EXPECT_EQ(incident.controller().transitions().back().detail,
            "filter did not reach its position in time");
  incident.step_until([] { return false; }, 0.1);
  EXPECT_TRUE(incident.world().in_safe_state());
}

// Chatter during an incident holds the alarm raised; when the panel really
// clears meanwhile, the alarm counts as cleared once the line has been
// steady for the debounce after the chatter, and then the configured
// on_alarm_cleared applies (stop: water off, idle).
TEST(FaultEdges, ChatterHoldsTheAlarmUntilARealClearingOutlastsTheDebounce) {
  // The panel clears while the fire is sprayed, this far into the chatter.
  // Not so soon after the alarm that the world's drives, settling after
  // each move, or its valve may not have brought the water yet.
  static constexpr double kPanelClearsS = 9.0;
  constexpr double kChatterS = 0.8;
  constexpr double kClearsIntoChatterS = 0.37;
  Incident incident([](sim::Scenario& scenario) { scenario.alarms.at(0).clear_s = kPanelClearsS; });
  ASSERT_TRUE(incident.step_until(
      [&] { return incident.controller().state() == SupervisorState::spray_track; }, 30.0));
  ASSERT_LT(incident.world().now_s(), kPanelClearsS - kClearsIntoChatterS)
      << "the scenario has changed";
  ASSERT_FALSE(incident.step_until(
      [&] { return incident.controller().state() != SupervisorState::spray_track; },
      kPanelClearsS - kClearsIntoChatterS - incident.world().now_s()))
      << "the scenario has changed: the fire is no longer sprayed when the panel clears";
  sim::ScenarioFault chatter = fault_of(sim::FaultKind::alarm_chatter);
  chatter.duration_s = kChatterS;
  const double chatter_ends_s = incident.world().now_s() + kChatterS;
  incident.world().inject(chatter);
  ASSERT_TRUE(incident.step_until(
      [&] { return incident.controller().state() != SupervisorState::spray_track; }, 3.0));
  const auto cleared_s = incident.transition_at(TransitionReason::alarm_cleared, 0.0);
  ASSERT_TRUE(cleared_s);
  const double debounce_s = incident.config().control.fire_alarm.debounce_s;
  const double cycle_s = 1.0 / incident.config().control.frame_rate_hz;
  EXPECT_GE(*cleared_s, chatter_ends_s + debounce_s - 1e-6);
  EXPECT_LE(*cleared_s, chatter_ends_s + debounce_s + cycle_s + 0.01);
  EXPECT_EQ(incident.controller().state(), SupervisorState::idle);
  // The world's valve, once the cycle's outputs have reached it.
  incident.controller().step();
  EXPECT_FALSE(incident.world().water().valve_open);
  EXPECT_FALSE(incident.world().water().pump_on);
}

// The debounce is the only filter: a line that toggles more slowly than it
// is taken at its word, and its raised spells start incidents.
TEST(FaultEdges, ChatterSlowerThanTheDebounceIsTakenForRealAlarms) {
  Incident incident;
  ASSERT_TRUE(incident.step_until([&] { return incident.world().now_s() >= 0.2; }, 1.0));
  sim::ScenarioFault chatter = fault_of(sim::FaultKind::alarm_chatter);
  chatter.toggle_s = 2.0 * incident.config().control.fire_alarm.debounce_s;
  chatter.duration_s = 1.0;
  incident.world().inject(chatter);
  ASSERT_TRUE(incident.step_until(
      [&] { return incident.controller().state() == SupervisorState::scan; }, 1.0));
  EXPECT_LT(incident.world().now_s(), 1.5) << "before the panel's alarm";
}

// Safe and still from a fast move. A halt brakes the drives at their
// acceleration limit, so from speed v they stand still about v / a after
// it, once their position loops have settled; the matrix strikes at each
// state's first cycle, when the axes have barely started to move. Here an
// e-stop strikes while a joint truly turns at kFastDps or more.
TEST(FaultEdges, AnEStopDuringAFastMoveIsSafeAtOnceAndStillOnceTheDrivesHaveBraked) {
  constexpr double kFastDps = 20.0;
  // The position loop's settling (5 Hz bandwidth, critically damped) from
  // the braking's lag to below SimWorld::kStillDps, and a cycle.
  constexpr double kSettleS = 0.3;
  Incident incident;
  double speed_dps = 0.0;
  ASSERT_TRUE(incident.step_until(
      [&] {
        const sim::SimWorld::JointSpeeds speeds = incident.world().true_joint_speeds();
        speed_dps = std::max(std::abs(speeds.theta1_dps), std::abs(speeds.theta2_dps));
        return speed_dps >= kFastDps;
      },
      30.0))
      << "the joints never turned at " << kFastDps << " deg/s: the scenario has changed";
  const double strike_s = incident.world().now_s();
  incident.world().inject(fault_of(sim::FaultKind::estop));
  incident.step_until([] { return false; }, 2.0);
  ASSERT_EQ(incident.controller().state(), SupervisorState::fault);
  const auto safe_since_s = incident.world().safe_since_s();
  const auto still_since_s = incident.world().axes_still_since_s();
  ASSERT_TRUE(safe_since_s && still_since_s) << "not safe and still 2 s after the e-stop";
  const double safe_s = *safe_since_s - strike_s;
  const double still_s = std::max(*safe_since_s, *still_since_s) - strike_s;
  const double braking_s = speed_dps / incident.world().scenario().robot.max_acceleration_dps2;
  std::printf("e-stop at %.1f deg/s: safe after %.3f s, safe and still after %.3f s\n", speed_dps,
              safe_s, still_s);
  EXPECT_LE(safe_s, kSafeWithinS);
  EXPECT_LE(still_s, kSafeWithinS + braking_s + kSettleS);
}

// keep_water configured for a camera failure alone: a failed camera
// delivers no frames, and that must not count as a second fault (a stall,
// configured to stop) that closes the kept water a cycle or two later.
TEST(FaultEdges, KeepingTheWaterForACameraFailureAloneKeepsItForTheConfiguredTime) {
  static constexpr double kKeptS = 2.0;
  Incident incident({}, [](app::FiretrackConfig& config) {
    config.control.faults.safe_state[TransitionReason::camera_failed] =
        control::SafeState::keep_water;
    config.control.faults.fail_operational_max_s = kKeptS;
  });
  ASSERT_TRUE(incident.step_until(
      [&] { return incident.controller().state() == SupervisorState::spray_track; }, 30.0));
  incident.world().inject(fault_of(sim::FaultKind::camera_failed));
  ASSERT_TRUE(incident.step_until(
      [&] { return incident.controller().state() == SupervisorState::fault; }, 1.0));
  EXPECT_EQ(incident.controller().status().fault, TransitionReason::camera_failed);
  const double fault_s = incident.world().now_s();
  double kept_until_s = fault_s;
  incident.step_until([] { return false; }, kKeptS + 0.5,
                      [&] {
                        if (incident.world().water().valve_open)
                          kept_until_s = incident.world().now_s();
                      });
  EXPECT_GE(kept_until_s - fault_s, kKeptS - 0.1);
  EXPECT_LE(kept_until_s - fault_s, kKeptS + 0.1);
  EXPECT_TRUE(incident.world().in_safe_state());
}

}  // namespace
}  // namespace firetrack::hil
