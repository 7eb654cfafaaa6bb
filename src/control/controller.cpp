// The control cycle: inputs, fault supervision, the state's behaviour,
// outputs. The states' behaviour is in controller_search.cpp and
// controller_spray.cpp.

#include "firetrack/control/controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "firetrack/control/transition_table.hpp"

namespace firetrack::control {
namespace {

constexpr std::size_t kJointHistory = 32;
// A reset sends the drives a fault reset, which their drivers carry out on
// threads of their own (a CiA 402 node may be set up afresh): this long the
// reset waits for them to report healthy before it lapses.
constexpr double kAxisResetWaitS = 3.0;

std::string join(const std::vector<std::string>& lines) {
  std::ostringstream out;
  for (const std::string& line : lines) out << line << "\n";
  return out.str();
}

ScanPlan make_plan(const ControlConfig& config, const ControlModel& model) {
  if (const std::vector<std::string> problems = validate(config); !problems.empty()) {
    throw std::invalid_argument("control configuration: " + join(problems));
  }
  auto plan =
      plan_scan(model.localiser, model.aim_solver.limits(), config.scan, config.frame_rate_hz);
  if (!plan) throw std::invalid_argument("scan: " + plan.error());
  return *plan;
}

}  // namespace

Controller::Controller(const ControlConfig& config, const ControlModel& model,
                       hal::Devices& devices)
    : config_(config),
      model_(model),
      frame_check_(model.localiser.camera().intrinsics().width_px,
                   model.localiser.camera().intrinsics().height_px, config.flame.quality,
                   config.jet.quality),
      devices_(devices),
      plan_(make_plan(config, model)),
      flame_detector_(config.flame),
      flame_tracker_(config.tracker),
      landing_detector_(config.jet),
      alarm_(config.fire_alarm, false),
      estop_(config.estop, true),
      flow_(config.water_flow, false),
      joint_history_(kJointHistory),
      aim_tracker_(config.track),
      aim_map_(config.aim_map) {
  started_at_ = state_since_ = devices_.clock.now();
  devices_.azimuth.enable();
  devices_.elevation.enable();
  request_filter(hal::FilterPosition::ir_in, started_at_);
  write_outputs();
}

void Controller::step() {
  hal::Frame& frame = frame_;
  frame_delivered_ = false;
  // Half a period of slack, so that a frame a little late is still waited
  // for, while a stalled camera does not stop the cycle (the e-stop and the
  // other faults are still watched).
  const double wait_s = 1.5 / config_.frame_rate_hz;
  const hal::CameraResult result = devices_.camera.wait_for_frame(hal::from_seconds(wait_s), frame);
  // The cycle's own work, on the real clock: what the cycle-time budget
  // and the daemon's overrun count are about.
  const auto work_started = std::chrono::steady_clock::now();
  const hal::Timestamp now = devices_.clock.now();
  ++status_.cycles;
  status_.cycle_at = now;
  const hal::Frame* usable = nullptr;
  if (result == hal::CameraResult::frame) {
    ++status_.frames;
    FrameCheckResult checked = frame_check_.check(frame);
    if (checked.fault == FrameFault::none) {
      last_frame_at_ = now;
      unusable_since_usable_.clear();
      frame_delivered_ = true;
      usable = &frame;
    } else {
      // Never handed to a state, so nothing is aimed from it; a run of
      // them is a camera stall, as no frames at all would be.
      ++status_.unusable_frames;
      unusable_since_usable_ = std::move(checked.problem);
      frame_delivered_ = checked.fault == FrameFault::content;
    }
  }
  read_inputs(now);
  if (shut_down_) {
    write_outputs();
    return;
  }

  const std::vector<ActiveFault> faults = active_faults(now, result);
  status_.faults_present.reset();
  for (const ActiveFault& fault : faults) {
    status_.faults_present.set(static_cast<std::size_t>(fault.reason));
  }
  if (!faults.empty() && status_.state != SupervisorState::fault) {
    status_.fault = faults.front().reason;
    transition(SupervisorState::fault, faults.front().reason, faults.front().detail);
  }

  if (maintenance_requested_ && status_.state != SupervisorState::maintenance &&
      status_.state != SupervisorState::fault) {
    transition(SupervisorState::maintenance, TransitionReason::maintenance_requested);
  }

  switch (status_.state) {
    case SupervisorState::idle:
      run_idle(now);
      break;
    case SupervisorState::scan:
      run_scan(now, usable);
      break;
    case SupervisorState::locate:
      run_locate(now, usable);
      break;
    case SupervisorState::compensate:
      run_compensate(now);
      break;
    case SupervisorState::spray_track:
      run_spray(now, usable);
      break;
    case SupervisorState::soak:
      run_soak(now, usable);
      break;
    case SupervisorState::verify:
      run_verify(now, usable);
      break;
    case SupervisorState::fault:
      run_fault(now, faults);
      break;
    case SupervisorState::maintenance:
      run_maintenance(now, usable);
      break;
  }
  reset_requested_ = false;
  // Taken only where they apply (maintenance): elsewhere they lapse.
  test_shots_requested_ = false;
  aim_map_reset_requested_ = false;
  write_outputs();
  if (!failed_outputs_.empty()) {
    status_.faults_present.set(static_cast<std::size_t>(TransitionReason::output_failed));
  }
  if (!failed_outputs_.empty() && status_.state != SupervisorState::fault) {
    // Now, not next cycle: the rest of the safe state must not wait.
    status_.fault = TransitionReason::output_failed;
    transition(SupervisorState::fault, TransitionReason::output_failed,
               "could not write: " + failed_outputs_);
  }
  status_.last_cycle_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - work_started)
          .count();
}

void Controller::shut_down() {
  shut_down_ = true;
  enter_safe_state();
}

void Controller::read_inputs(hal::Timestamp now) {
  status_.alarm = alarm_.update(devices_.fire_alarm.read(), now);
  status_.estop = estop_.update(devices_.estop.read(), now);
  status_.water_flow = flow_.update(devices_.water_flow.read(), now);
  azimuth_ = devices_.azimuth.status();
  elevation_ = devices_.elevation.status();
  filter_ = devices_.filter.status();
  status_.joints = {azimuth_.position_deg, elevation_.position_deg};
  joint_history_[joint_history_next_] = {now, status_.joints};
  joint_history_next_ = (joint_history_next_ + 1) % joint_history_.size();
}

std::vector<Controller::ActiveFault> Controller::active_faults(hal::Timestamp now,
                                                               hal::CameraResult camera) {
  std::vector<ActiveFault> faults;
  if (status_.estop) {
    const std::string why = devices_.estop.error();
    faults.push_back({TransitionReason::estop,
                      why.empty() ? "e-stop input asserted" : "e-stop input unreadable: " + why});
  }
  for (const hal::AxisStatus* axis : {&azimuth_, &elevation_}) {
    const char* which = axis == &azimuth_ ? "joint 1" : "joint 2";
    if (axis->fault == hal::AxisFault::communication_lost) {
      faults.push_back({TransitionReason::axis_communication_lost,
                        std::string(which) + ": " + axis->fault_detail});
    } else if (axis->fault != hal::AxisFault::none) {
      faults.push_back(
          {TransitionReason::axis_fault, std::string(which) + ": " + axis->fault_detail});
    }
  }
  if (!failed_outputs_.empty()) {
    faults.push_back({TransitionReason::output_failed, "could not write: " + failed_outputs_});
  }
  if (status_.valve_open && water_confirmed_) {
    // Timed from the raw drop, not the debounced one: the debounce only
    // hides chatter, and stacking both delays would hold the fault back.
    const auto missing_since = flow_.inactive_since();
    if (missing_since && now - *missing_since >= hal::from_seconds(config_.faults.flow_loss_s)) {
      faults.push_back(
          {TransitionReason::flow_lost, "the flow switch dropped while the valve was open"});
    }
  }
  if (camera == hal::CameraResult::failed) {
    faults.push_back({TransitionReason::camera_failed, devices_.camera.error()});
  }
  const hal::Timestamp last_frame = last_frame_at_.value_or(started_at_);
  // A camera that reports a failure delivers no frames because of it: no
  // stall besides, which might be configured to stop water that the
  // failure's own safe state keeps.
  if (camera != hal::CameraResult::failed &&
      now - last_frame > hal::from_seconds(config_.faults.camera_stall_s)) {
    std::ostringstream message;
    if (unusable_since_usable_.empty()) {
      message << "no frame for " << hal::seconds(now - last_frame) << " s";
    } else {
      message << "no usable frame for " << hal::seconds(now - last_frame)
              << " s: the frames arrive unusable (the last: " << unusable_since_usable_ << ")";
    }
    faults.push_back({TransitionReason::camera_stall, message.str()});
  }
  if (filter_.fault) {
    faults.push_back({TransitionReason::filter_not_in_position, "filter: " + *filter_.fault});
  }
  if (filter_requested_at_) {
    const hal::Duration elapsed = now - *filter_requested_at_;
    if (filter_.position == filter_.requested) {
      filter_requested_at_.reset();
    } else if (filter_.position == filter_from_ && filter_from_ != hal::FilterPosition::moving &&
               elapsed > hal::from_seconds(config_.faults.filter_leave_s)) {
      // (Asked again while moving, it has no end position to leave: only
      // the travel time is checked.)
      faults.push_back(
          {TransitionReason::filter_not_in_position, "filter did not leave its position"});
    } else if (elapsed > hal::from_seconds(config_.faults.filter_travel_s)) {
      faults.push_back(
          {TransitionReason::filter_not_in_position, "filter did not reach its position in time"});
    }
  }
  return faults;
}

void Controller::write_outputs() {
  const bool spraying = status_.valve_open;
  const bool fire_confirmed = std::any_of(fires_.begin(), fires_.end(), [](const KnownFire& fire) {
    return fire.inside_radius && !fire.out;
  });
  failed_outputs_.clear();
  const auto write = [this](hal::DigitalOut& output, bool high, const char* what) {
    if (output.write(high)) return;
    if (!failed_outputs_.empty()) failed_outputs_ += "; ";
    failed_outputs_ += what;
    if (const std::string why = output.error(); !why.empty()) failed_outputs_ += " (" + why + ")";
  };
  write(devices_.valve, status_.valve_open == config_.valve_active_high, "valve");
  write(devices_.pump, status_.pump_on == config_.pump_active_high, "pump");
  write(devices_.fire_confirmed_relay, fire_confirmed == config_.relays_active_high,
        "fire-confirmed relay");
  write(devices_.spraying_relay, spraying == config_.relays_active_high, "spraying relay");
  write(devices_.fault_relay,
        (status_.state == SupervisorState::fault) == config_.fault_relay_active_high,
        "fault relay");
}

bool Controller::transition(SupervisorState to, TransitionReason reason, std::string detail) {
  const SupervisorState from = status_.state;
  if (!is_legal(from, to, reason)) return false;
  if (test_run_.phase == TestShotPhase::running) {
    // Leaving maintenance ends the sequence first, so that no state after
    // it (not even a fail-operational fault) finds the test water on.
    end_test_shots(TestShotPhase::aborted,
                   std::string(name(reason)) + (detail.empty() ? "" : ": " + detail));
  }
  const hal::Timestamp now = devices_.clock.now();
  transitions_.push({now, from, to, reason, std::move(detail)});
  status_.state = to;
  state_since_ = now;
  if (to == SupervisorState::fault) {
    enter_fault_state(reason, now);
  } else if (to == SupervisorState::maintenance || to == SupervisorState::idle) {
    enter_safe_state();
  }
  return true;
}

void Controller::enter_safe_state() {
  stop_water();
  valve_opened_at_.reset();
  status_.target_m.reset();
  status_.landing_m.reset();
  status_.landing_error_m.reset();
  halt_axes();
  // Outputs now, not at the end of the cycle: the safe state must not wait.
  write_outputs();
}

void Controller::enter_fault_state(TransitionReason fault, hal::Timestamp now) {
  const SafeState safe_state = safe_state_for(config_.faults, fault);
  if (safe_state == SafeState::keep_water && status_.valve_open && water_confirmed_) {
    // Fail-operational: the aim holds, the water stays on the fire.
    halt_axes();
    kept_water_until_ = now + hal::from_seconds(config_.faults.fail_operational_max_s);
    status_.water_kept_in_fault = true;
    write_outputs();
    return;
  }
  enter_safe_state();
  disable_axes_when_halted_ = safe_state == SafeState::stop_and_disable;
}

void Controller::run_fault(hal::Timestamp now, const std::vector<ActiveFault>& faults) {
  if (kept_water_until_) {
    // Any fault not configured to keep the water, the time running out or
    // the alarm clearing closes it.
    bool close = now >= *kept_water_until_ || !status_.alarm;
    for (const ActiveFault& fault : faults) {
      close |= safe_state_for(config_.faults, fault.reason) != SafeState::keep_water;
    }
    if (close) {
      kept_water_until_.reset();
      status_.water_kept_in_fault = false;
      stop_water();
      valve_opened_at_.reset();
      write_outputs();
    }
  }
  for (const ActiveFault& fault : faults) {
    if (safe_state_for(config_.faults, fault.reason) == SafeState::stop_and_disable) {
      disable_axes_when_halted_ = true;
    }
  }
  if (disable_axes_when_halted_ && std::abs(azimuth_.velocity_dps) < 0.01 &&
      std::abs(elevation_.velocity_dps) < 0.01) {
    devices_.azimuth.disable();
    devices_.elevation.disable();
    disable_axes_when_halted_ = false;
  }
  const auto any_fault = [&](auto is_one) {
    return std::any_of(faults.begin(), faults.end(), is_one);
  };
  if (reset_requested_ && any_fault([](const ActiveFault& fault) {
        return fault.reason == TransitionReason::axis_fault ||
               fault.reason == TransitionReason::axis_communication_lost;
      })) {
    // A drive's latched fault (and on CiA 402 a lost link) goes only with a
    // fault reset: send it now and wait for the drives to report healthy.
    devices_.azimuth.reset_fault();
    devices_.elevation.reset_fault();
    axis_reset_until_ = now + hal::from_seconds(kAxisResetWaitS);
  }
  if (axis_reset_until_ && now > *axis_reset_until_) axis_reset_until_.reset();
  if (!reset_requested_ && !axis_reset_until_) return;
  // Some causes only show whether they have cleared when tried again: a
  // reset retries the filter's move and reopens a camera that failed or
  // stalled; one still broken is a fault again within its deadline.
  const bool camera_at_fault = any_fault([](const ActiveFault& fault) {
    return fault.reason == TransitionReason::camera_failed ||
           fault.reason == TransitionReason::camera_stall;
  });
  const bool camera_reopened = reset_requested_ && camera_at_fault && devices_.camera.reopen();
  // The stall deadline runs from now: a reopened camera needs a frame's
  // time to deliver (also while the reset still waits for the drives).
  if (camera_reopened) last_frame_at_ = now;
  const bool cleared = std::all_of(faults.begin(), faults.end(), [&](const ActiveFault& fault) {
    return fault.reason == TransitionReason::filter_not_in_position ||
           (camera_reopened && (fault.reason == TransitionReason::camera_failed ||
                                fault.reason == TransitionReason::camera_stall));
  });
  if (cleared) {
    devices_.azimuth.reset_fault();
    devices_.elevation.reset_fault();
    devices_.azimuth.enable();
    devices_.elevation.enable();
    request_filter(hal::FilterPosition::ir_in, now, true);
    // The camera's stall deadline runs from now: a reopened camera needs a
    // frame's time to deliver.
    last_frame_at_ = now;
    axis_reset_until_.reset();
    status_.fault.reset();
    kept_water_until_.reset();
    status_.water_kept_in_fault = false;
    disable_axes_when_halted_ = false;
    transition(SupervisorState::idle, TransitionReason::reset);
  }
}

bool Controller::alarm_cleared_ends_incident() {
  if (status_.alarm) return false;
  const bool spraying_a_fire = status_.state == SupervisorState::compensate ||
                               status_.state == SupervisorState::spray_track ||
                               status_.state == SupervisorState::soak ||
                               status_.state == SupervisorState::verify;
  if (spraying_a_fire && config_.incident.on_alarm_cleared == AlarmClearedAction::finish) {
    return false;
  }
  transition(SupervisorState::idle, TransitionReason::alarm_cleared);
  return true;
}

bool Controller::trusted(const hal::Frame& frame, hal::FilterPosition wanted) const {
  return frame.filter == wanted && filter_.position == wanted && !filter_requested_at_ &&
         frame.captured >= filter_.settled_at + hal::from_seconds(config_.faults.filter_settle_s);
}

void Controller::request_filter(hal::FilterPosition position, hal::Timestamp now, bool retry) {
  if (filter_.requested == position && !filter_.fault && !retry) return;
  filter_from_ = filter_.position;
  filter_requested_at_ = now;
  devices_.filter.request(position);
  filter_ = devices_.filter.status();
}

geometry::JointAngles Controller::joints_at(hal::Timestamp captured) const {
  // The latest sample at or before the capture: the axes moved on since.
  const JointSample* best = nullptr;
  for (const JointSample& sample : joint_history_) {
    if (sample.at <= captured && (!best || sample.at > best->at)) best = &sample;
  }
  return best ? best->joints : status_.joints;
}

void Controller::move_axes(const geometry::JointAngles& target, double speed_dps) {
  devices_.azimuth.move_to(target.theta1_deg, speed_dps);
  devices_.elevation.move_to(target.theta2_deg, speed_dps);
}

bool Controller::axes_on(const geometry::JointAngles& target, double tolerance_deg) const {
  return azimuth_.settled && elevation_.settled &&
         std::abs(azimuth_.position_deg - target.theta1_deg) <= tolerance_deg &&
         std::abs(elevation_.position_deg - target.theta2_deg) <= tolerance_deg;
}

void Controller::halt_axes() {
  devices_.azimuth.halt();
  devices_.elevation.halt();
}

}  // namespace firetrack::control
