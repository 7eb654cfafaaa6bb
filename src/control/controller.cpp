// The control cycle: the frame, the inputs, fault supervision, the state's
// step, the outputs; and the one door between states. The states' own
// behaviour is in states/.

#include "firetrack/control/controller.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <sstream>
#include <stdexcept>

namespace firetrack::control {
namespace {

double thread_cpu_ms() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) * 1e3 + static_cast<double>(now.tv_nsec) * 1e-6;
}

}  // namespace

namespace {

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

bool is_incident_state(SupervisorState state) {
  switch (state) {
    case SupervisorState::scan:
    case SupervisorState::locate:
    case SupervisorState::compensate:
    case SupervisorState::spray_track:
    case SupervisorState::soak:
    case SupervisorState::verify:
      return true;
    case SupervisorState::idle:
    case SupervisorState::fault:
    case SupervisorState::maintenance:
      return false;
  }
  return false;
}

// The states in which water is on a fire (or about to be).
bool is_spraying_state(SupervisorState state) {
  return state == SupervisorState::compensate || state == SupervisorState::spray_track ||
         state == SupervisorState::soak || state == SupervisorState::verify;
}

}  // namespace

Controller::Controller(const ControlConfig& config, const ControlModel& model,
                       hal::Devices& devices)
    : config_(config),
      model_(model),
      plan_(make_plan(config_, model_)),
      frame_check_(model.localiser.camera().intrinsics().width_px,
                   model.localiser.camera().intrinsics().height_px, config.flame.quality,
                   config.jet.quality),
      mission_(config_, model_, devices, plan_) {
  mission_.started_at = devices.clock.now();
  devices.azimuth.enable();
  devices.elevation.enable();
  mission_.request_filter(hal::FilterPosition::ir_in, mission_.started_at);
  mission_.write_outputs();
}

void Controller::step() {
  hal::Devices& devices = mission_.devices;
  ControllerStatus& status = mission_.status;
  frame_delivered_ = false;
  // Half a period of slack, so that a frame a little late is still waited
  // for, while a stalled camera does not stop the cycle (the e-stop and the
  // other faults are still watched).
  const double wait_s = 1.5 / config_.frame_rate_hz;
  const hal::CameraResult result = devices.camera.wait_for_frame(hal::from_seconds(wait_s), frame_);
  // The cycle's own work, on the real clock: what the cycle-time budget
  // and the daemon's overrun count are about.
  const auto work_started = std::chrono::steady_clock::now();
  const double work_started_cpu_ms = thread_cpu_ms();
  const hal::Timestamp now = devices.clock.now();
  ++status.cycles;
  status.cycle_at = now;
  const hal::Frame* usable = nullptr;
  if (result == hal::CameraResult::frame) {
    ++status.frames;
    FrameCheckResult checked = frame_check_.check(frame_);
    if (checked.fault == FrameFault::none) {
      mission_.last_frame_at = now;
      unusable_since_usable_.clear();
      frame_delivered_ = true;
      usable = &frame_;
    } else {
      // Never handed to a state, so nothing is aimed from it; a run of
      // them is a camera stall, as no frames at all would be.
      ++status.unusable_frames;
      unusable_since_usable_ = std::move(checked.problem);
      frame_delivered_ = checked.fault == FrameFault::content;
    }
  }
  read_inputs(now);
  mission_.keep_water_off_frame(usable, now);
  if (shut_down_) {
    mission_.write_outputs();
    return;
  }

  const std::vector<ActiveFault> faults = active_faults(now, result);
  status.faults_present.reset();
  for (const ActiveFault& fault : faults) {
    status.faults_present.set(static_cast<std::size_t>(fault.reason));
  }
  if (!faults.empty() && status.state != SupervisorState::fault) {
    const ActiveFault& first = faults.front();
    machine_.transition(mission_, {FaultState(first.reason), first.reason, first.detail});
  }
  if (mission_.requests.maintenance && status.state != SupervisorState::maintenance &&
      status.state != SupervisorState::fault) {
    machine_.transition(mission_,
                        {MaintenanceState(), TransitionReason::maintenance_requested, {}});
  }

  if (alarm_cleared_ends_incident()) {
    machine_.transition(mission_, {IdleState(), TransitionReason::alarm_cleared, {}});
  } else {
    machine_.step(mission_, Cycle{now, usable, faults});
  }
  mission_.step_light(now, usable);
  mission_.update_status(now, is_incident_state(status.state));
  // Taken only where they apply (fault, maintenance): elsewhere they lapse.
  mission_.requests.reset = false;
  mission_.requests.test_shots = false;
  mission_.requests.aim_map_reset = false;
  mission_.write_outputs();
  if (!mission_.failed_outputs.empty()) {
    status.faults_present.set(static_cast<std::size_t>(TransitionReason::output_failed));
    if (status.state != SupervisorState::fault) {
      // Now, not next cycle: the rest of the safe state must not wait.
      machine_.transition(
          mission_, {FaultState(TransitionReason::output_failed), TransitionReason::output_failed,
                     "could not write: " + mission_.failed_outputs});
    }
  }
  status.last_cycle_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - work_started)
          .count();
  status.last_cycle_cpu_ms = thread_cpu_ms() - work_started_cpu_ms;
}

std::string Controller::shut_down() {
  shut_down_ = true;
  mission_.enter_safe_state();
  return mission_.failed_outputs;
}

void Controller::read_inputs(hal::Timestamp now) {
  hal::Devices& devices = mission_.devices;
  ControllerStatus& status = mission_.status;
  MissionContext::Inputs& inputs = mission_.inputs;
  status.alarm = inputs.alarm.update(devices.fire_alarm.read(), now);
  status.estop = inputs.estop.update(devices.estop.read(), now);
  status.water_flow = inputs.flow.update(devices.water_flow.read(), now);
  mission_.read.azimuth = devices.azimuth.status();
  mission_.read.elevation = devices.elevation.status();
  mission_.read.filter = devices.filter.status();
  status.joints = {mission_.read.azimuth.position_deg, mission_.read.elevation.position_deg};
  mission_.joint_history.record(now, status.joints);
  mission_.launch_history.record(now, status.joints);
}

std::vector<ActiveFault> Controller::active_faults(hal::Timestamp now, hal::CameraResult camera) {
  hal::Devices& devices = mission_.devices;
  const ControllerStatus& status = mission_.status;
  const MissionContext::Readings& read = mission_.read;
  std::vector<ActiveFault> faults;
  if (status.estop) {
    const std::string why = devices.estop.error();
    faults.push_back({TransitionReason::estop,
                      why.empty() ? "e-stop input asserted" : "e-stop input unreadable: " + why});
  }
  for (const hal::AxisStatus* axis : {&read.azimuth, &read.elevation}) {
    const char* which = axis == &read.azimuth ? "joint 1" : "joint 2";
    if (axis->fault == hal::AxisFault::communication_lost) {
      faults.push_back({TransitionReason::axis_communication_lost,
                        std::string(which) + ": " + axis->fault_detail});
    } else if (axis->fault != hal::AxisFault::none) {
      faults.push_back(
          {TransitionReason::axis_fault, std::string(which) + ": " + axis->fault_detail});
    }
  }
  if (!mission_.failed_outputs.empty()) {
    faults.push_back(
        {TransitionReason::output_failed, "could not write: " + mission_.failed_outputs});
  }
  if (status.valve_open && mission_.water.confirmed) {
    // Timed from the raw drop, not the debounced one: the debounce only
    // hides chatter, and stacking both delays would hold the fault back.
    const auto missing_since = mission_.inputs.flow.inactive_since();
    if (missing_since && now - *missing_since >= hal::from_seconds(config_.faults.flow_loss_s)) {
      faults.push_back(
          {TransitionReason::flow_lost, "the flow switch dropped while the valve was open"});
    }
  }
  if (status.valve_open) {
    valve_closed_since_.reset();
  } else if (!valve_closed_since_) {
    valve_closed_since_ = status.cycles == 1 ? mission_.started_at : now;
  }
  if (!status.valve_open && status.water_flow &&
      now - *valve_closed_since_ >= hal::from_seconds(config_.faults.water_stop_s)) {
    // Nothing the controller does closes it (a valve stuck open, its output
    // stuck energised): the safe state stops the pump and reports it.
    std::ostringstream message;
    message << "the flow switch still reports water " << hal::seconds(now - *valve_closed_since_)
            << " s after the valve was commanded closed";
    faults.push_back({TransitionReason::water_not_stopped, message.str()});
  }
  if (camera == hal::CameraResult::failed) {
    faults.push_back({TransitionReason::camera_failed, devices.camera.error()});
  }
  const hal::Timestamp last_frame = mission_.last_frame_at.value_or(mission_.started_at);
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
  if (read.filter.fault) {
    faults.push_back({TransitionReason::filter_not_in_position, "filter: " + *read.filter.fault});
  }
  MissionContext::FilterMove& move = mission_.filter_move;
  if (move.requested_at) {
    const hal::Duration elapsed = now - *move.requested_at;
    if (read.filter.position == read.filter.requested) {
      move.requested_at.reset();
    } else if (read.filter.position == move.from && move.from != hal::FilterPosition::moving &&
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

bool Controller::alarm_cleared_ends_incident() const {
  const SupervisorState state = mission_.status.state;
  if (mission_.status.alarm || !is_incident_state(state)) return false;
  return !(is_spraying_state(state) &&
           config_.incident.on_alarm_cleared == AlarmClearedAction::finish);
}

}  // namespace firetrack::control
