#include "firetrack/control/control_config.hpp"

#include <cmath>
#include <sstream>

namespace firetrack::control {
namespace {

class Checker {
 public:
  void positive(const char* key, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) add(key, value, "must be positive");
  }
  void non_negative(const char* key, double value) {
    if (!(value >= 0.0) || !std::isfinite(value)) add(key, value, "must be zero or more");
  }
  void at_least(const char* key, double value, double minimum) {
    if (!(value >= minimum)) {
      std::ostringstream rule;
      rule << "must be at least " << minimum;
      add(key, value, rule.str());
    }
  }
  void fraction(const char* key, double value) {
    if (!(value > 0.0 && value <= 1.0)) add(key, value, "must be in (0, 1]");
  }
  std::vector<std::string> problems;

 private:
  void add(const char* key, double value, const std::string& rule) {
    std::ostringstream line;
    line << key << " = " << value << ": " << rule;
    problems.push_back(line.str());
  }
};

}  // namespace

bool fail_operational_allowed(TransitionReason fault) {
  switch (fault) {
    case TransitionReason::camera_stall:
    case TransitionReason::camera_failed:
    case TransitionReason::filter_not_in_position:
      return true;
    default:
      // The e-stop always stops; a drive fault or a lost drive may leave the
      // nozzle moving; without flow there is no water to keep; a failed
      // output may already have closed the valve or be stuck open.
      return false;
  }
}

SafeState safe_state_for(const FaultConfig& faults, TransitionReason fault) {
  const auto found = faults.safe_state.find(fault);
  if (found == faults.safe_state.end()) return SafeState::stop;
  if (found->second == SafeState::keep_water && !fail_operational_allowed(fault)) {
    return SafeState::stop;
  }
  return found->second;
}

std::vector<std::string> validate(const ControlConfig& config) {
  Checker check;
  check.positive("frame_rate_hz", config.frame_rate_hz);
  for (const auto& [key, wiring] : {std::pair{"fire_alarm.debounce_s", config.fire_alarm},
                                    std::pair{"estop.debounce_s", config.estop},
                                    std::pair{"water_flow.debounce_s", config.water_flow}}) {
    check.non_negative(key, wiring.debounce_s);
  }
  if (!(config.scan.azimuth_max_deg > config.scan.azimuth_min_deg)) {
    check.problems.push_back("scan.azimuth_max_deg must be above scan.azimuth_min_deg");
  }
  check.non_negative("scan.ring_overlap_fraction", config.scan.ring_overlap_fraction);
  check.at_least("scan.frames_in_view", config.scan.frames_in_view, 1);
  check.positive("scan.max_speed_dps", config.scan.max_speed_dps);
  check.non_negative("scan.min_range_m", config.scan.min_range_m);
  check.at_least("locate.max_confirm_frames", config.locate.max_confirm_frames,
                 config.tracker.window_frames);
  check.non_negative("locate.ignore_radius_m", config.locate.ignore_radius_m);
  check.positive("compensate.move_speed_dps", config.compensate.move_speed_dps);
  check.positive("compensate.on_target_tolerance_deg", config.compensate.on_target_tolerance_deg);
  check.positive("compensate.flow_confirm_timeout_s", config.compensate.flow_confirm_timeout_s);
  check.fraction("track.gain", config.track.gain);
  check.at_least("track.flight_time_factor", config.track.flight_time_factor, 1.0);
  check.non_negative("track.settle_margin_s", config.track.settle_margin_s);
  check.at_least("track.landing_samples", config.track.landing_samples, 1);
  check.positive("track.max_landing_spread_m", config.track.max_landing_spread_m);
  check.positive("track.landing_gate_m", config.track.landing_gate_m);
  check.non_negative("track.deadband_m", config.track.deadband_m);
  check.non_negative("track.max_drift_mps", config.track.max_drift_mps);
  check.positive("track.max_step_deg", config.track.max_step_deg);
  check.non_negative("track.max_total_correction_deg", config.track.max_total_correction_deg);
  check.positive("track.correction_speed_dps", config.track.correction_speed_dps);
  check.positive("track.ir_check_period_s", config.track.ir_check_period_s);
  check.at_least("track.ir_check_frames", config.track.ir_check_frames, 1);
  check.at_least("track.absent_checks_to_soak", config.track.absent_checks_to_soak, 1);
  check.positive("track.fire_match_radius_m", config.track.fire_match_radius_m);
  check.positive("track.open_loop_check_after_s", config.track.open_loop_check_after_s);
  check.non_negative("soak.soak_s", config.soak.soak_s);
  check.positive("soak.verify_s", config.soak.verify_s);
  check.positive("faults.camera_stall_s", config.faults.camera_stall_s);
  check.positive("faults.filter_leave_s", config.faults.filter_leave_s);
  check.positive("faults.filter_travel_s", config.faults.filter_travel_s);
  check.non_negative("faults.filter_settle_s", config.faults.filter_settle_s);
  check.positive("faults.flow_loss_s", config.faults.flow_loss_s);
  check.positive("faults.fail_operational_max_s", config.faults.fail_operational_max_s);
  for (const auto& [fault, safe_state] : config.faults.safe_state) {
    const std::string key = "faults.safe_state." + std::string(name(fault));
    if (!is_fault_reason(fault)) {
      check.problems.push_back(key + ": not a fault");
    } else if (safe_state == SafeState::keep_water && !fail_operational_allowed(fault)) {
      check.problems.push_back(key +
                               " = \"keep_water\": not allowed for this fault (the water "
                               "cannot be trusted to go where it was aimed, or must stop)");
    }
  }
  if (const std::string tracker = vision::validate(config.tracker); !tracker.empty()) {
    check.problems.push_back("tracker: " + tracker);
  }
  return check.problems;
}

}  // namespace firetrack::control
