// Maintenance mode and its test-shot sequence (docs/commissioning-shots.md):
// each configured aim in turn, the water on for the configured time, the
// pair (command, the landing point settled in view) recorded and taught to
// the aim map, the water off for a pause, then the next aim.

#include <algorithm>
#include <cmath>
#include <sstream>

#include "firetrack/control/controller.hpp"

namespace firetrack::control {

std::string_view name(TestShotPhase phase) {
  switch (phase) {
    case TestShotPhase::none:
      return "none";
    case TestShotPhase::running:
      return "running";
    case TestShotPhase::complete:
      return "complete";
    case TestShotPhase::aborted:
      return "aborted";
  }
  return "unknown";
}

void Controller::run_maintenance(hal::Timestamp now, const hal::Frame* frame) {
  if (!maintenance_requested_) {
    // transition() ends a running sequence on the way out.
    transition(SupervisorState::idle, TransitionReason::maintenance_ended);
    return;
  }
  if (aim_map_reset_requested_) aim_map_.reset();
  if (test_shots_requested_ && test_run_.phase != TestShotPhase::running) start_test_shots(now);
  if (test_run_.phase != TestShotPhase::running) return;
  // The raw input, not the debounced one: stopping the test water can only
  // make things safer, so it does not wait out the debounce.
  if (alarm_.raw_active() || status_.alarm) {
    end_test_shots(TestShotPhase::aborted, "the fire alarm was raised");
    test_run_.aborted_by_alarm = true;
    return;
  }
  run_test_shot(now, frame);
}

void Controller::start_test_shots(hal::Timestamp now) {
  const TestShotsConfig& shots = config_.test_shots;
  const std::uint32_t previous_run = test_run_.run;
  test_run_ = TestShotRun{};
  test_run_.run = previous_run + 1;
  test_plan_.clear();
  for (const double azimuth_deg : shots.azimuths_deg) {
    for (const double elevation_deg : shots.elevations_deg) {
      test_plan_.push_back({azimuth_deg, elevation_deg});
    }
  }
  test_run_.planned = test_plan_.size();
  if (!shots.enabled || test_plan_.empty()) {
    end_test_shots(TestShotPhase::aborted,
                   "test shots are not enabled ([control.test_shots] enabled = false)");
    return;
  }
  if (alarm_.raw_active() || status_.alarm) {
    end_test_shots(TestShotPhase::aborted, "refused: the fire alarm is active");
    test_run_.aborted_by_alarm = true;
    return;
  }
  test_run_.phase = TestShotPhase::running;
  test_index_ = 0;
  aim_test_shot(now);
}

void Controller::aim_test_shot(hal::Timestamp now) {
  command_ = test_plan_[test_index_];
  move_axes(command_, config_.compensate.move_speed_dps);
  predict_jet(command_);
  request_filter(hal::FilterPosition::visible, now);
  status_.landing_m.reset();
  test_step_ = TestShotStep::aiming;
  test_step_since_ = now;
}

void Controller::run_test_shot(hal::Timestamp now, const hal::Frame* frame) {
  request_filter(hal::FilterPosition::visible, now);
  const double step_s = hal::seconds(now - test_step_since_);
  switch (test_step_) {
    case TestShotStep::aiming: {
      if (!axes_on(command_, config_.compensate.on_target_tolerance_deg)) {
        // The longest move there is, at the configured speed, with room to
        // spare: an axis still not there has a problem of its own.
        const double move_limit_s = 360.0 / config_.compensate.move_speed_dps + 10.0;
        if (step_s > move_limit_s) {
          std::ostringstream reason;
          reason << "test shot " << test_index_ + 1 << ": the axes did not reach theta1 "
                 << command_.theta1_deg << " theta2 " << command_.theta2_deg << " deg in "
                 << move_limit_s << " s";
          end_test_shots(TestShotPhase::aborted, reason.str());
        }
        return;
      }
      status_.pump_on = config_.compensate.use_pump;
      status_.valve_open = true;
      valve_opened_at_ = now;
      water_confirmed_ = false;
      test_shot_landing_m_.reset();
      test_step_ = TestShotStep::watering;
      test_step_since_ = now;
      return;
    }
    case TestShotStep::watering: {
      if (!water_confirmed_) {
        if (status_.water_flow) {
          water_confirmed_ = true;
          const double settle_s =
              config_.track.flight_time_factor * flight_time_s_ + config_.track.settle_margin_s;
          aim_tracker_.start(command_, now + hal::from_seconds(settle_s));
          test_step_since_ = now;
        } else if (now - *valve_opened_at_ >
                   hal::from_seconds(config_.compensate.flow_confirm_timeout_s)) {
          // The same finding as in an incident, and as serious: the panel
          // must hear of it, so it is a fault, not a failed shot.
          status_.fault = TransitionReason::no_water_flow;
          std::ostringstream detail;
          detail << "test shot " << test_index_ + 1
                 << ": the flow switch did not confirm water after the valve opened";
          transition(SupervisorState::fault, TransitionReason::no_water_flow, detail.str());
        }
        return;
      }
      if (frame && trusted(*frame, hal::FilterPosition::visible)) observe_landing(*frame);
      // The last landing point that had settled: a stray detection in the
      // final window does not lose a shot that settled before it.
      if (const auto settled = aim_tracker_.settled_landing()) test_shot_landing_m_ = settled;
      if (now - *valve_opened_at_ < hal::from_seconds(config_.test_shots.spray_s)) return;
      const std::optional<Eigen::Vector2d> settled = test_shot_landing_m_;
      test_run_.shots.push_back({command_, settled, test_step_since_});
      if (settled) teach_aim_map(*settled);
      stop_water();
      valve_opened_at_.reset();
      write_outputs();
      test_step_ = TestShotStep::pausing;
      test_step_since_ = now;
      return;
    }
    case TestShotStep::pausing: {
      if (step_s < config_.test_shots.pause_s) return;
      ++test_index_;
      if (test_index_ >= test_plan_.size()) {
        end_test_shots(TestShotPhase::complete, {});
      } else {
        aim_test_shot(now);
      }
      return;
    }
  }
}

void Controller::end_test_shots(TestShotPhase phase, std::string reason) {
  const bool was_running = test_run_.phase == TestShotPhase::running;
  test_run_.phase = phase;
  test_run_.abort_reason = std::move(reason);
  if (!was_running) return;
  stop_water();
  valve_opened_at_.reset();
  status_.landing_m.reset();
  halt_axes();
  // Now, not at the end of the cycle.
  write_outputs();
}

}  // namespace firetrack::control
