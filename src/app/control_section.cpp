#include "firetrack/app/control_section.hpp"

#include <sstream>

#include "table_integers.hpp"

namespace firetrack::app {
namespace {

using config::NumberRange;
using config::TableReader;

// Bounds that catch a unit slip (milliseconds for seconds, a percentage for
// a share) while leaving any real installation room.
const NumberRange kSeconds = NumberRange::between(0.0, 600.0);
const NumberRange kPositiveSeconds = NumberRange::positive(600.0);
const NumberRange kSpeed = NumberRange::positive(360.0);

void read_input(TableReader& table, control::InputWiring& wiring) {
  wiring.active_high = table.boolean_or("active_high", wiring.active_high);
  wiring.debounce_s =
      table.number_or("debounce_s", wiring.debounce_s, NumberRange::between(0.0, 10.0));
  table.reject_unknown_keys();
}

void read_outputs(TableReader& table, control::ControlConfig& control) {
  control.valve_active_high = table.boolean_or("valve_active_high", control.valve_active_high);
  control.pump_active_high = table.boolean_or("pump_active_high", control.pump_active_high);
  control.relays_active_high = table.boolean_or("relays_active_high", control.relays_active_high);
  control.fault_relay_active_high =
      table.boolean_or("fault_relay_active_high", control.fault_relay_active_high);
  table.reject_unknown_keys();
}

void read_scan(TableReader& table, control::ScanConfig& scan) {
  scan.azimuth_min_deg =
      table.number_or("azimuth_min_deg", scan.azimuth_min_deg, NumberRange::between(-720.0, 720.0));
  scan.azimuth_max_deg =
      table.number_or("azimuth_max_deg", scan.azimuth_max_deg, NumberRange::between(-720.0, 720.0));
  scan.ring_overlap_fraction = table.number_or("ring_overlap_fraction", scan.ring_overlap_fraction,
                                               NumberRange::between(0.0, 0.5));
  scan.frames_in_view = read_int(table, "frames_in_view", scan.frames_in_view, 1, 1000);
  scan.max_speed_dps = table.number_or("max_speed_dps", scan.max_speed_dps, kSpeed);
  scan.min_range_m =
      table.number_or("min_range_m", scan.min_range_m, NumberRange::between(0.0, 500.0));
  table.reject_unknown_keys();
}

void read_locate(TableReader& table, control::LocateConfig& locate) {
  locate.max_confirm_frames =
      read_int(table, "max_confirm_frames", locate.max_confirm_frames, 1, 1000);
  const std::string choice = table.choice_or(
      "choice",
      locate.choice == control::FireChoice::largest_first ? "largest_first" : "nearest_first",
      {"largest_first", "nearest_first"});
  locate.choice = choice == "nearest_first" ? control::FireChoice::nearest_first
                                            : control::FireChoice::largest_first;
  locate.ignore_radius_m =
      table.number_or("ignore_radius_m", locate.ignore_radius_m, NumberRange::between(0.0, 50.0));
  locate.retry_rejected_after_s =
      table.number_or("retry_rejected_after_s", locate.retry_rejected_after_s, kSeconds);
  table.reject_unknown_keys();
}

void read_compensate(TableReader& table, control::CompensateConfig& compensate) {
  compensate.move_speed_dps = table.number_or("move_speed_dps", compensate.move_speed_dps, kSpeed);
  compensate.on_target_tolerance_deg = table.number_or(
      "on_target_tolerance_deg", compensate.on_target_tolerance_deg, NumberRange::positive(5.0));
  compensate.use_pump = table.boolean_or("use_pump", compensate.use_pump);
  compensate.flow_confirm_timeout_s = table.number_or(
      "flow_confirm_timeout_s", compensate.flow_confirm_timeout_s, kPositiveSeconds);
  table.reject_unknown_keys();
}

void read_track(TableReader& table, control::TrackConfig& track) {
  track.gain = table.number_or("gain", track.gain, NumberRange::positive(1.0));
  track.flight_time_factor = table.number_or("flight_time_factor", track.flight_time_factor,
                                             NumberRange::between(1.0, 10.0));
  track.settle_margin_s = table.number_or("settle_margin_s", track.settle_margin_s, kSeconds);
  track.landing_samples = read_int(table, "landing_samples", track.landing_samples, 1, 100);
  track.max_landing_spread_m = table.number_or("max_landing_spread_m", track.max_landing_spread_m,
                                               NumberRange::positive(50.0));
  track.landing_gate_m =
      table.number_or("landing_gate_m", track.landing_gate_m, NumberRange::positive(100.0));
  track.deadband_m =
      table.number_or("deadband_m", track.deadband_m, NumberRange::between(0.0, 10.0));
  track.follow_drift = table.boolean_or("follow_drift", track.follow_drift);
  track.max_drift_mps =
      table.number_or("max_drift_mps", track.max_drift_mps, NumberRange::between(0.0, 10.0));
  track.min_drift_mps =
      table.number_or("min_drift_mps", track.min_drift_mps, NumberRange::between(0.0, 10.0));
  track.drift_max_aim_change_deg = table.number_or(
      "drift_max_aim_change_deg", track.drift_max_aim_change_deg, NumberRange::positive(10.0));
  track.max_step_deg =
      table.number_or("max_step_deg", track.max_step_deg, NumberRange::positive(30.0));
  track.max_total_correction_deg = table.number_or(
      "max_total_correction_deg", track.max_total_correction_deg, NumberRange::between(0.0, 45.0));
  track.correction_speed_dps =
      table.number_or("correction_speed_dps", track.correction_speed_dps, kSpeed);
  track.ir_check_period_s =
      table.number_or("ir_check_period_s", track.ir_check_period_s, kPositiveSeconds);
  track.ir_check_frames = read_int(table, "ir_check_frames", track.ir_check_frames, 1, 100);
  track.absent_checks_to_soak =
      read_int(table, "absent_checks_to_soak", track.absent_checks_to_soak, 1, 100);
  track.open_loop_check_after_s =
      table.number_or("open_loop_check_after_s", track.open_loop_check_after_s, kPositiveSeconds);
  track.fire_match_radius_m = table.number_or("fire_match_radius_m", track.fire_match_radius_m,
                                              NumberRange::positive(50.0));
  table.reject_unknown_keys();
}

void read_soak(TableReader& table, control::SoakConfig& soak) {
  soak.soak_s = table.number_or("soak_s", soak.soak_s, kSeconds);
  soak.verify_s = table.number_or("verify_s", soak.verify_s, kSeconds);
  table.reject_unknown_keys();
}

void read_aim_map(TableReader& table, control::AimMapConfig& aim_map) {
  aim_map.enabled = table.boolean_or("enabled", aim_map.enabled);
  aim_map.azimuth_bin_deg =
      table.number_or("azimuth_bin_deg", aim_map.azimuth_bin_deg, NumberRange::positive(180.0));
  aim_map.range_bin_m =
      table.number_or("range_bin_m", aim_map.range_bin_m, NumberRange::positive(100.0));
  aim_map.max_correction_deg = table.number_or("max_correction_deg", aim_map.max_correction_deg,
                                               NumberRange::between(0.0, 10.0));
  aim_map.min_samples = read_int(table, "min_samples", aim_map.min_samples, 1, 1000);
  aim_map.max_weight_samples =
      read_int(table, "max_weight_samples", aim_map.max_weight_samples, 1, 1000);
  table.reject_retired_key("learn_within_m",
                           "no longer used: every settled shot teaches the map, wherever it "
                           "landed (docs/aim-map.md); remove the key");
  table.reject_unknown_keys();
}

// One key per fault reason, each naming its safe state; a key that is not
// a fault's name is left unread and so reported as unknown.
void read_safe_states(TableReader& table, control::FaultConfig& faults) {
  for (int index = 0; index <= static_cast<int>(control::TransitionReason::output_failed);
       ++index) {
    const auto fault = static_cast<control::TransitionReason>(index);
    const std::string key(control::name(fault));
    if (!control::is_fault_reason(fault) || !table.has(key)) continue;
    const std::string value =
        table.choice_or(key, "stop", {"stop", "stop_and_disable", "keep_water"});
    control::SafeState safe_state = control::SafeState::stop;
    if (value == "stop_and_disable") safe_state = control::SafeState::stop_and_disable;
    if (value == "keep_water") {
      if (!control::fail_operational_allowed(fault)) {
        table.report(key,
                     "\"keep_water\" is not allowed for this fault: only camera_stall, "
                     "camera_failed and filter_not_in_position may keep the water on");
        continue;
      }
      safe_state = control::SafeState::keep_water;
    }
    faults.safe_state[fault] = safe_state;
  }
  table.reject_unknown_keys();
}

void read_faults(TableReader& table, control::FaultConfig& faults) {
  const NumberRange short_time = NumberRange::positive(10.0);
  faults.camera_stall_s = table.number_or("camera_stall_s", faults.camera_stall_s, short_time);
  faults.filter_leave_s = table.number_or("filter_leave_s", faults.filter_leave_s, short_time);
  faults.filter_travel_s = table.number_or("filter_travel_s", faults.filter_travel_s, short_time);
  faults.filter_settle_s =
      table.number_or("filter_settle_s", faults.filter_settle_s, NumberRange::between(0.0, 10.0));
  faults.flow_loss_s = table.number_or("flow_loss_s", faults.flow_loss_s, short_time);
  faults.fail_operational_max_s =
      table.number_or("fail_operational_max_s", faults.fail_operational_max_s, kPositiveSeconds);
  if (auto safe_states = table.optional_table("safe_state")) read_safe_states(*safe_states, faults);
  table.reject_unknown_keys();
}

void read_incident(TableReader& table, control::IncidentConfig& incident) {
  const std::string cleared = table.choice_or(
      "on_alarm_cleared",
      incident.on_alarm_cleared == control::AlarmClearedAction::stop ? "stop" : "finish",
      {"stop", "finish"});
  incident.on_alarm_cleared =
      cleared == "finish" ? control::AlarmClearedAction::finish : control::AlarmClearedAction::stop;
  const std::string after = table.choice_or(
      "after_fires_out",
      incident.after_fires_out == control::AfterFiresOut::idle ? "idle" : "keep_scanning",
      {"keep_scanning", "idle"});
  incident.after_fires_out =
      after == "idle" ? control::AfterFiresOut::idle : control::AfterFiresOut::keep_scanning;
  table.reject_unknown_keys();
}

}  // namespace

void read_test_shots(TableReader& table, control::TestShotsConfig& shots,
                     const geometry::AimLimits& limits) {
  shots.enabled = table.boolean_or("enabled", shots.enabled);
  const NumberRange any_angle = NumberRange::between(-360.0, 360.0);
  shots.azimuths_deg = table.numbers_or("azimuths_deg", shots.azimuths_deg, 0, any_angle);
  shots.elevations_deg = table.numbers_or("elevations_deg", shots.elevations_deg, 0, any_angle);
  shots.spray_s = table.number_or("spray_s", shots.spray_s, kPositiveSeconds);
  table.reject_retired_key("max_spray_s",
                           "replaced by spray_s: the valve now stays open for spray_s per shot, "
                           "and the shot records the landing point settled by then");
  shots.pause_s = table.number_or("pause_s", shots.pause_s, kSeconds);
  if (shots.enabled && (shots.azimuths_deg.empty() || shots.elevations_deg.empty())) {
    table.report(shots.azimuths_deg.empty() ? "azimuths_deg" : "elevations_deg",
                 "enabled test shots need at least one azimuth and one elevation");
  }
  const auto outside = [&table](const char* key, const std::vector<double>& angles, double min_deg,
                                double max_deg, const char* joint) {
    for (const double angle : angles) {
      if (angle >= min_deg && angle <= max_deg) continue;
      std::ostringstream message;
      message << angle << " deg is outside " << joint << "'s limits " << min_deg << " .. "
              << max_deg << " deg ([robot])";
      table.report(key, message.str());
    }
  };
  outside("azimuths_deg", shots.azimuths_deg, limits.joint1_min_deg, limits.joint1_max_deg,
          "joint 1");
  outside("elevations_deg", shots.elevations_deg, limits.joint2_min_deg, limits.joint2_max_deg,
          "joint 2");
  table.reject_unknown_keys();
}

void read_control(TableReader& table, control::ControlConfig& control,
                  const geometry::AimLimits& limits) {
  control.frame_rate_hz =
      table.number_or("frame_rate_hz", control.frame_rate_hz, NumberRange::positive(1000.0));
  if (auto input = table.optional_table("fire_alarm")) read_input(*input, control.fire_alarm);
  if (auto input = table.optional_table("estop")) read_input(*input, control.estop);
  if (auto input = table.optional_table("water_flow")) read_input(*input, control.water_flow);
  if (auto outputs = table.optional_table("outputs")) read_outputs(*outputs, control);
  if (auto scan = table.optional_table("scan")) read_scan(*scan, control.scan);
  if (auto locate = table.optional_table("locate")) read_locate(*locate, control.locate);
  if (auto compensate = table.optional_table("compensate")) {
    read_compensate(*compensate, control.compensate);
  }
  if (auto track = table.optional_table("track")) read_track(*track, control.track);
  if (auto soak = table.optional_table("soak")) read_soak(*soak, control.soak);
  if (auto aim_map = table.optional_table("aim_map")) read_aim_map(*aim_map, control.aim_map);
  if (auto shots = table.optional_table("test_shots")) {
    read_test_shots(*shots, control.test_shots, limits);
  }
  if (auto faults = table.optional_table("faults")) read_faults(*faults, control.faults);
  if (auto incident = table.optional_table("incident")) read_incident(*incident, control.incident);
  table.reject_unknown_keys();
}

}  // namespace firetrack::app
