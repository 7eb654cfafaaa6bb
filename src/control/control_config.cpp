#include "firetrack/control/control_config.hpp"

namespace firetrack::control {
namespace {

using config::Keys;
using config::NumberRange;

// Bounds that catch a unit slip (milliseconds for seconds, a percentage for
// a share) while leaving any real installation room.
const NumberRange kSeconds = NumberRange::between(0.0, 600.0);
const NumberRange kPositiveSeconds = NumberRange::positive(600.0);
const NumberRange kShortTime = NumberRange::positive(10.0);
const NumberRange kSpeed = NumberRange::positive(360.0);
const NumberRange kAzimuth = NumberRange::between(-720.0, 720.0);

Keys<ControlConfig> root_keys() {
  return {config::number("frame_rate_hz", &ControlConfig::frame_rate_hz,
                         NumberRange::positive(1000.0), "frames/s",
                         "the camera's frame rate: scan speeds and timeouts follow from it")};
}

Keys<InputWiring> input_keys() {
  return {config::boolean("active_high", &InputWiring::active_high,
                          "the electrical level that means asserted is high"),
          config::number("debounce_s", &InputWiring::debounce_s, NumberRange::between(0.0, 10.0),
                         "s", "how long a change must last before it counts")};
}

Keys<ControlConfig> output_keys() {
  return {
      config::boolean("valve_active_high", &ControlConfig::valve_active_high,
                      "a high level opens the valve"),
      config::boolean("pump_active_high", &ControlConfig::pump_active_high,
                      "a high level runs the pump"),
      config::boolean("relays_active_high", &ControlConfig::relays_active_high,
                      "a high level closes the fire-confirmed and spraying relays"),
      config::boolean("fault_relay_active_high", &ControlConfig::fault_relay_active_high,
                      "a high level closes the fault relay (active low: energised while healthy)"),
  };
}

Keys<ScanConfig> scan_keys() {
  return {
      config::number("azimuth_min_deg", &ScanConfig::azimuth_min_deg, kAzimuth, "deg",
                     "start of the azimuth sector to sweep (joint 1)"),
      config::number("azimuth_max_deg", &ScanConfig::azimuth_max_deg, kAzimuth, "deg",
                     "end of the azimuth sector to sweep (joint 1)"),
      config::number("ring_overlap_fraction", &ScanConfig::ring_overlap_fraction,
                     NumberRange::between(0.0, 0.5), "",
                     "share of the camera's vertical field by which neighbouring rings overlap"),
      config::integer("frames_in_view", &ScanConfig::frames_in_view, 1, 1000, "frames",
                      "every ground point stays in view this long as the camera sweeps past"),
      config::number("max_speed_dps", &ScanConfig::max_speed_dps, kSpeed, "deg/s",
                     "top sweep speed"),
      config::number("min_range_m", &ScanConfig::min_range_m, NumberRange::between(0.0, 500.0), "m",
                     "nearest ground range to cover (0: down to the point below the robot)"),
      config::choice(
          "order", &ScanConfig::order,
          {{"inner_first", ScanOrder::inner_first}, {"outer_first", ScanOrder::outer_first}},
          "which ring the scan sweeps first (the paper: inner_first; the outer ring "
          "holds most of the area)"),
      config::choice(
          "turns", &ScanConfig::turns,
          {{"at_sector_ends", ScanTurns::at_sector_ends}, {"after_dwell", ScanTurns::after_dwell}},
          "where a sweep turns back: at the sector's ends (a first ring started part "
          "way finished in the next round), or once the sector's edge has been in "
          "view for the dwell (each ring whole in its turn)"),
  };
}

Keys<LocateConfig> locate_keys() {
  return {
      config::integer("max_confirm_frames", &LocateConfig::max_confirm_frames, 1, 1000, "frames",
                      "frames to confirm a candidate once stopped on it"),
      config::choice("choice", &LocateConfig::choice,
                     {{"largest_first", FireChoice::largest_first},
                      {"nearest_first", FireChoice::nearest_first}},
                     "which fire first when several burn"),
      config::number("ignore_radius_m", &LocateConfig::ignore_radius_m,
                     NumberRange::between(0.0, 50.0), "m",
                     "a candidate this close to one rejected before does not stop the scan"),
      config::number("retry_rejected_after_s", &LocateConfig::retry_rejected_after_s, kSeconds, "s",
                     "a rejected candidate is tried again after this long"),
      config::number("radius_tolerance_deg", &LocateConfig::radius_tolerance_deg,
                     NumberRange::between(0.0, 5.0), "deg",
                     "a fire localised beyond the radius by what this line-of-sight error "
                     "moves a point there counts as inside"),
      config::boolean("stop_first", &LocateConfig::stop_first,
                      "halt the sweep and let the axes settle before turning to a candidate "
                      "(false: straight from the sweep, sooner)"),
  };
}

Keys<CompensateConfig> compensate_keys() {
  return {
      config::number("move_speed_dps", &CompensateConfig::move_speed_dps, kSpeed, "deg/s",
                     "speed of the move to the compensated aim"),
      config::number("on_target_tolerance_deg", &CompensateConfig::on_target_tolerance_deg,
                     NumberRange::positive(5.0), "deg",
                     "both axes within this of their targets count as on aim"),
      config::boolean("use_pump", &CompensateConfig::use_pump, "run the pump with the valve"),
      config::number("flow_confirm_timeout_s", &CompensateConfig::flow_confirm_timeout_s,
                     kPositiveSeconds, "s",
                     "the flow switch must confirm water this long after the valve opens"),
      config::number("stale_flow_s", &CompensateConfig::stale_flow_s, NumberRange::positive(60.0),
                     "s",
                     "a flow reading already there when the valve opens confirms the water only "
                     "once it has dropped and come back, or after this long"),
  };
}

Keys<TrackConfig> track_keys() {
  return {
      config::choice(
          "loop", &TrackConfig::loop,
          {{"settled_window", TrackLoop::settled_window}, {"launch_aim", TrackLoop::launch_aim}},
          "settled_window: wait the flight after each aim change, then correct once "
          "from a window of landings; launch_aim: each landing put down to the aim its "
          "water left at, corrected every launch_correction_period_s"),
      config::number("gain", &TrackConfig::gain, NumberRange::positive(1.0), "",
                     "share of the landing error corrected per step"),
      config::number("launch_window_s", &TrackConfig::launch_window_s,
                     NumberRange::between(0.05, 10.0), "s",
                     "launch_aim: the landings of this last stretch make one correction"),
      config::number("launch_correction_period_s", &TrackConfig::launch_correction_period_s,
                     NumberRange::between(0.05, 10.0), "s",
                     "launch_aim: at most one correction per this"),
      config::number("launch_gain", &TrackConfig::launch_gain, NumberRange::positive(1.0), "",
                     "launch_aim: share of the landing error corrected per correction"),
      config::number("flight_time_factor", &TrackConfig::flight_time_factor,
                     NumberRange::between(1.0, 10.0), "",
                     "after an aim change, wait the predicted time of flight times this"),
      config::number("settle_margin_s", &TrackConfig::settle_margin_s, kSeconds, "s",
                     "and this much more before the landing point counts as settled"),
      config::integer("landing_samples", &TrackConfig::landing_samples, 1, 100, "",
                      "settled landing points per correction"),
      config::number("max_landing_spread_m", &TrackConfig::max_landing_spread_m,
                     NumberRange::positive(50.0), "m", "the spread those points may show"),
      config::number("landing_azimuth_tolerance_deg", &TrackConfig::landing_azimuth_tolerance_deg,
                     NumberRange::positive(90.0), "deg",
                     "a landing point traced from the nozzle to a splash is the jet's where its "
                     "bearing is within this of the nozzle's azimuth"),
      config::retired<TrackConfig>(
          "landing_gate_m",
          "no longer used: a landing point is judged by the image (traced from the nozzle to a "
          "splash, on the ground, along the jet's azimuth: landing_azimuth_tolerance_deg), not "
          "by its distance from the model's prediction; remove the key"),
      config::number("deadband_m", &TrackConfig::deadband_m, NumberRange::between(0.0, 10.0), "m",
                     "no correction below this error"),
      config::boolean("follow_drift", &TrackConfig::follow_drift,
                      "follow a steady drift of the water (pressure or wind changing)"),
      config::number("max_drift_mps", &TrackConfig::max_drift_mps, NumberRange::between(0.0, 10.0),
                     "m/s", "the fastest drift followed"),
      config::number("min_drift_mps", &TrackConfig::min_drift_mps, NumberRange::between(0.0, 10.0),
                     "m/s", "a slower drift is noise"),
      config::number("drift_max_aim_change_deg", &TrackConfig::drift_max_aim_change_deg,
                     NumberRange::positive(10.0), "deg",
                     "windows fitted for the drift lie within this of each other's aim"),
      config::number("max_step_deg", &TrackConfig::max_step_deg, NumberRange::positive(30.0), "deg",
                     "largest correction per step"),
      config::number("max_total_correction_deg", &TrackConfig::max_total_correction_deg,
                     NumberRange::between(0.0, 45.0), "deg",
                     "largest correction in total from the first aim"),
      config::number("correction_speed_dps", &TrackConfig::correction_speed_dps, kSpeed, "deg/s",
                     "speed of a correction move"),
      config::number("ir_check_period_s", &TrackConfig::ir_check_period_s, kPositiveSeconds, "s",
                     "period of the IR checks of the fire while spraying"),
      config::integer("ir_check_frames", &TrackConfig::ir_check_frames, 1, 100, "frames",
                      "frames per IR check"),
      config::integer("absent_checks_to_soak", &TrackConfig::absent_checks_to_soak, 1, 100, "",
                      "the flame absent on this many checks in a row: soak"),
      config::number("open_loop_check_after_s", &TrackConfig::open_loop_check_after_s,
                     kPositiveSeconds, "s",
                     "aiming open loop with the fire out of view, turn the camera to it after "
                     "this long"),
      config::number("fire_match_radius_m", &TrackConfig::fire_match_radius_m,
                     NumberRange::positive(50.0), "m",
                     "a flame this close to the fire being sprayed is that fire"),
  };
}

Keys<SoakConfig> soak_keys() {
  return {config::number("soak_s", &SoakConfig::soak_s, kSeconds, "s",
                         "keep spraying this long after the flame is gone"),
          config::number("verify_s", &SoakConfig::verify_s, kPositiveSeconds, "s",
                         "then watch the fire for this long")};
}

Keys<AimMapConfig> aim_map_keys() {
  return {
      config::boolean("enabled", &AimMapConfig::enabled, "learn and use the site's aim map"),
      config::number("azimuth_bin_deg", &AimMapConfig::azimuth_bin_deg,
                     NumberRange::positive(180.0), "deg", "bin width in ground azimuth"),
      config::number("range_bin_m", &AimMapConfig::range_bin_m, NumberRange::positive(100.0), "m",
                     "bin width in ground range"),
      config::number("max_correction_deg", &AimMapConfig::max_correction_deg,
                     NumberRange::between(0.0, 10.0), "deg",
                     "the map never moves the first shot further than this from the model"),
      config::integer("min_samples", &AimMapConfig::min_samples, 1, 1000, "",
                      "a bin is used once this many shots taught it"),
      config::integer("max_weight_samples", &AimMapConfig::max_weight_samples, 1, 1000, "",
                      "the running mean's weight never falls below 1 / this"),
      config::retired<AimMapConfig>("learn_within_m",
                                    "no longer used: every settled shot teaches the map, wherever "
                                    "it landed (docs/aim-map.md); remove the key"),
  };
}

Keys<JetLearningConfig> jet_learning_keys() {
  return {
      config::boolean("enabled", &JetLearningConfig::enabled,
                      "fit the real jet's drag and velocity coefficient to settled landings"),
      config::integer("min_shots", &JetLearningConfig::min_shots, 1, 1000, "",
                      "pairs (command, settled landing) before the jet is fitted"),
      config::integer("max_shots", &JetLearningConfig::max_shots, 1, 1000, "",
                      "the newest this many pairs are kept and fitted"),
      config::number("drag_min_per_m", &JetLearningConfig::drag_min_per_m,
                     NumberRange::positive(1.0), "1/m", "the least drag the fit may find"),
      config::number("drag_max_per_m", &JetLearningConfig::drag_max_per_m,
                     NumberRange::positive(1.0), "1/m", "the most drag the fit may find"),
      config::number("velocity_coefficient_min", &JetLearningConfig::velocity_coefficient_min,
                     NumberRange::positive(2.0), "",
                     "the least exit speed over Bernoulli's at the configured pressure"),
      config::number("velocity_coefficient_max", &JetLearningConfig::velocity_coefficient_max,
                     NumberRange::positive(2.0), "",
                     "the most (above 1 where the supply gives more than configured)"),
  };
}

Keys<ReachConfig> reach_keys() {
  return {
      config::choice("beyond_reach", &ReachConfig::beyond_reach,
                     {{"report", BeyondReach::report}, {"nearest", BeyondReach::nearest}},
                     "a fire beyond the fitted reach: reported and the water stopped on it, or "
                     "the water kept on the nearest point the jet reaches"),
      config::integer("min_shots", &ReachConfig::min_shots, 1, 1000, "",
                      "pairs the jet must be fitted to before a fire is called beyond its reach"),
      config::number("margin_m", &ReachConfig::margin_m, NumberRange::between(0.0, 50.0), "m",
                     "beyond reach: farther than the fitted reach by more than this"),
      config::number("nearest_inside_m", &ReachConfig::nearest_inside_m,
                     NumberRange::between(0.0, 20.0), "m",
                     "\"nearest\" aims this far inside the fitted reach"),
      config::number("not_reached_warning_s", &ReachConfig::not_reached_warning_s, kSeconds, "s",
                     "water that has not reached the fire this long after the flow was confirmed "
                     "raises a warning (0: never)"),
      config::number("reached_within_m", &ReachConfig::reached_within_m,
                     NumberRange::positive(20.0), "m",
                     "the water has reached the fire once a settled landing lies this close"),
      config::boolean("warnings_on_fault_relay", &ReachConfig::warnings_on_fault_relay,
                      "the fault relay drops while a warning lasts, as in a fault"),
  };
}

Keys<SweepConfig> sweep_keys() {
  return {
      config::boolean("enabled", &SweepConfig::enabled,
                      "a fire wider than the splash is wetted whole by stepping the aim over it"),
      config::number("wetted_radius_m", &SweepConfig::wetted_radius_m, NumberRange::positive(10.0),
                     "m", "the radius about the aim point the water is taken to wet, at the robot"),
      config::number("wetted_radius_per_m", &SweepConfig::wetted_radius_per_m,
                     NumberRange::between(0.0, 0.5), "m/m", "and its growth per metre of range"),
      config::number("extent_margin_m", &SweepConfig::extent_margin_m,
                     NumberRange::between(0.0, 5.0), "m",
                     "added to half the widest flame base seen: the radius the pattern covers"),
      config::number("max_fire_diameter_m", &SweepConfig::max_fire_diameter_m,
                     NumberRange::positive(50.0), "m",
                     "a wider flame base seen is taken as this wide"),
      config::number("min_radius_share", &SweepConfig::min_radius_share,
                     NumberRange::between(1.0, 10.0), "",
                     "a fire of at most this many wetted radii is held at its centre"),
      config::number("dwell_s", &SweepConfig::dwell_s, kPositiveSeconds, "s",
                     "at a station the aim alternates between its points this often"),
      config::number("station_s", &SweepConfig::station_s, kPositiveSeconds, "s",
                     "the water stays at each station of the front about this long"),
      config::number("station_step_share", &SweepConfig::station_step_share,
                     NumberRange::between(0.1, 1.0), "",
                     "the stations lie this share of the wetted radius apart"),
  };
}

Keys<TestShotsConfig> test_shots_keys() {
  const NumberRange any_angle = NumberRange::between(-360.0, 360.0);
  return {
      config::boolean("enabled", &TestShotsConfig::enabled,
                      "the sequence may be fired (firetrackd --test-shots, BMS command 5)"),
      config::numbers("azimuths_deg", &TestShotsConfig::azimuths_deg, 0, any_angle, "deg",
                      "joint 1 commands, within [robot]'s limits"),
      config::numbers("elevations_deg", &TestShotsConfig::elevations_deg, 0, any_angle, "deg",
                      "joint 2 commands, every one at each azimuth, within [robot]'s limits"),
      config::number("spray_s", &TestShotsConfig::spray_s, kPositiveSeconds, "s",
                     "the valve open this long per shot"),
      config::retired<TestShotsConfig>(
          "max_spray_s",
          "replaced by spray_s: the valve now stays open for spray_s per shot, and the shot "
          "records the landing point settled by then"),
      config::number("pause_s", &TestShotsConfig::pause_s, kSeconds, "s",
                     "the valve closed between shots"),
      config::number("max_extrapolation_deg", &TestShotsConfig::max_extrapolation_deg,
                     NumberRange::between(0.0, 30.0), "deg",
                     "fit-compensation refuses a fit whose highest shot's line of sight falls "
                     "short of atan(monitoring radius / H) by more than this"),
  };
}

Keys<FaultConfig> fault_keys() {
  return {
      config::number("camera_stall_s", &FaultConfig::camera_stall_s, kShortTime, "s",
                     "no usable frame for this long is a camera stall"),
      config::number("filter_leave_s", &FaultConfig::filter_leave_s, kShortTime, "s",
                     "a filter move must leave its end position within this"),
      config::number("filter_travel_s", &FaultConfig::filter_travel_s, kShortTime, "s",
                     "and arrive within this"),
      config::number("filter_settle_s", &FaultConfig::filter_settle_s,
                     NumberRange::between(0.0, 10.0), "s",
                     "frames are trusted this long after the filter arrived"),
      config::number("flow_loss_s", &FaultConfig::flow_loss_s, kShortTime, "s",
                     "while the valve is open the flow switch may drop for at most this long"),
      config::number("water_stop_s", &FaultConfig::water_stop_s, kShortTime, "s",
                     "the flow switch may report water for at most this long after the valve was "
                     "commanded closed: the valve's stroke, the switch's release delay and a "
                     "margin"),
      config::number("fail_operational_max_s", &FaultConfig::fail_operational_max_s,
                     kPositiveSeconds, "s", "kept water (keep_water) stays on at most this long"),
  };
}

const std::vector<std::pair<std::string, SafeState>>& safe_state_names() {
  static const std::vector<std::pair<std::string, SafeState>> names = {
      {"stop", SafeState::stop},
      {"stop_and_disable", SafeState::stop_and_disable},
      {"keep_water", SafeState::keep_water}};
  return names;
}

std::string_view name(SafeState safe_state) {
  for (const auto& [text, named] : safe_state_names()) {
    if (named == safe_state) return text;
  }
  return "stop";
}

// One key per fault reason, each naming its safe state; absent: stop.
Keys<FaultConfig> safe_state_keys() {
  Keys<FaultConfig> keys;
  std::vector<std::string> choices;
  for (const auto& named : safe_state_names()) choices.push_back(named.first);
  for (std::size_t index = 0; index < kTransitionReasonCount; ++index) {
    const auto fault = static_cast<TransitionReason>(index);
    if (!is_fault_reason(fault)) continue;
    keys.push_back(config::choice<FaultConfig>(
        std::string(name(fault)),
        [fault](const FaultConfig& faults) -> std::optional<std::string> {
          const auto found = faults.safe_state.find(fault);
          return std::string(
              name(found == faults.safe_state.end() ? SafeState::stop : found->second));
        },
        [fault](FaultConfig& faults, const std::string& text) {
          for (const auto& [choice, safe_state] : safe_state_names()) {
            if (choice == text) faults.safe_state[fault] = safe_state;
          }
        },
        choices, "the safe state after this fault"));
  }
  return keys;
}

Keys<IncidentConfig> incident_keys() {
  return {
      config::choice("on_alarm_cleared", &IncidentConfig::on_alarm_cleared,
                     {{"stop", AlarmClearedAction::stop}, {"finish", AlarmClearedAction::finish}},
                     "the alarm clearing: water off at once, or the fire being sprayed put out "
                     "first"),
      config::choice(
          "after_fires_out", &IncidentConfig::after_fires_out,
          {{"keep_scanning", AfterFiresOut::keep_scanning}, {"idle", AfterFiresOut::idle}},
          "after the last fire is out: scan on while the alarm lasts, or idle once a "
          "full scan finds none"),
  };
}

// The faults whose water may be kept, for the message that refuses others.
std::string fail_operational_faults() {
  std::vector<std::string> names;
  for (std::size_t index = 0; index < kTransitionReasonCount; ++index) {
    const auto fault = static_cast<TransitionReason>(index);
    if (is_fault_reason(fault) && fail_operational_allowed(fault)) {
      names.emplace_back(name(fault));
    }
  }
  std::string text;
  for (std::size_t index = 0; index < names.size(); ++index) {
    if (index > 0) text += index + 1 == names.size() ? " and " : ", ";
    text += names[index];
  }
  return text;
}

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
      // output may already have closed the valve or be stuck open; water
      // that does not stop cannot be kept, it is not the robot's.
      return false;
  }
}

config::Keys<LightConfig> light_keys() {
  return {
      config::number("dark_mean_grey", &LightConfig::dark_mean_grey,
                     config::NumberRange::between(1.0, 254.0), "grey",
                     "a visible frame darker than this on average (taken with the illuminator "
                     "off) is low light: the landing is looked for with the illuminator on, or "
                     "without one not at all (flame-only tracking)"),
      config::number("flame_only_reaim_m", &LightConfig::flame_only_reaim_m,
                     config::NumberRange::positive(10.0), "m",
                     "flame-only tracking re-aims once the fire's localised centre has moved "
                     "this far from the aim point"),
      config::number("blind_after_s", &LightConfig::blind_after_s,
                     config::NumberRange::positive(60.0), "s",
                     "lit, but no landing found in the lit view for this long beyond the "
                     "water's flight: flame-only tracking, the illuminator kept on and a landing "
                     "found there ending it"),
  };
}

SafeState safe_state_for(const FaultConfig& faults, TransitionReason fault) {
  const auto found = faults.safe_state.find(fault);
  if (found == faults.safe_state.end()) return SafeState::stop;
  if (found->second == SafeState::keep_water && !fail_operational_allowed(fault)) {
    return SafeState::stop;
  }
  return found->second;
}

const config::Tables<ControlConfig>& control_tables() {
  static const config::Tables<ControlConfig> tables = [] {
    const std::string doc = "docs/configuration.md";
    const auto whole = [](const ControlConfig& control) -> const ControlConfig& { return control; };
    const auto faults = [](const ControlConfig& control) -> const FaultConfig& {
      return control.faults;
    };
    return config::Tables<ControlConfig>{
        config::table<ControlConfig>("", doc, root_keys(), whole),
        config::table<ControlConfig>("fire_alarm", doc, input_keys(), &ControlConfig::fire_alarm),
        config::table<ControlConfig>("estop", doc, input_keys(), &ControlConfig::estop),
        config::table<ControlConfig>("water_flow", doc, input_keys(), &ControlConfig::water_flow),
        config::table<ControlConfig>("outputs", doc, output_keys(), whole),
        config::table<ControlConfig>("scan", doc, scan_keys(), &ControlConfig::scan),
        config::table<ControlConfig>("locate", doc, locate_keys(), &ControlConfig::locate),
        config::table<ControlConfig>("compensate", doc, compensate_keys(),
                                     &ControlConfig::compensate),
        config::table<ControlConfig>("track", doc, track_keys(), &ControlConfig::track),
        config::table<ControlConfig>("soak", doc, soak_keys(), &ControlConfig::soak),
        config::table<ControlConfig>("aim_map", "docs/aim-map.md", aim_map_keys(),
                                     &ControlConfig::aim_map),
        config::table<ControlConfig>("jet_learning", "docs/aim-map.md", jet_learning_keys(),
                                     &ControlConfig::jet_learning),
        config::table<ControlConfig>("reach", doc, reach_keys(), &ControlConfig::reach),
        config::table<ControlConfig>("sweep", doc, sweep_keys(), &ControlConfig::sweep),
        config::table<ControlConfig>("test_shots", "docs/commissioning-shots.md", test_shots_keys(),
                                     &ControlConfig::test_shots),
        config::table<ControlConfig>("faults", doc, fault_keys(), faults),
        config::table<ControlConfig>("faults.safe_state", doc, safe_state_keys(), faults),
        config::table<ControlConfig>("incident", doc, incident_keys(), &ControlConfig::incident),
        config::table<ControlConfig>("light", "docs/vision.md", light_keys(),
                                     &ControlConfig::light),
    };
  }();
  return tables;
}

std::vector<config::KeyProblem> validate_keys(const ControlConfig& config) {
  std::vector<config::KeyProblem> problems = config::check_tables(control_tables(), config);
  const auto add = [&problems](std::string key, std::string message) {
    problems.push_back({std::move(key), std::move(message)});
  };
  if (!(config.scan.azimuth_max_deg > config.scan.azimuth_min_deg)) {
    add("scan.azimuth_max_deg", "must be greater than scan.azimuth_min_deg");
  }
  if (config.locate.max_confirm_frames < config.tracker.window_frames) {
    add("locate.max_confirm_frames",
        "must be at least the flame tracker's window ([vision.tracker] window_frames = " +
            std::to_string(config.tracker.window_frames) + ")");
  }
  for (const auto& [fault, safe_state] : config.faults.safe_state) {
    const std::string key = "faults.safe_state." + std::string(name(fault));
    if (!is_fault_reason(fault)) {
      add(key, "not a fault");
    } else if (safe_state == SafeState::keep_water && !fail_operational_allowed(fault)) {
      add(key, "\"keep_water\" is not allowed for this fault: only " + fail_operational_faults() +
                   " may keep the water on");
    }
  }
  const JetLearningConfig& jet = config.jet_learning;
  if (!(jet.drag_max_per_m >= jet.drag_min_per_m)) {
    add("jet_learning.drag_max_per_m", "must be at least jet_learning.drag_min_per_m");
  }
  if (!(jet.velocity_coefficient_max >= jet.velocity_coefficient_min)) {
    add("jet_learning.velocity_coefficient_max",
        "must be at least jet_learning.velocity_coefficient_min");
  }
  if (jet.max_shots < jet.min_shots) {
    add("jet_learning.max_shots", "must be at least jet_learning.min_shots");
  }
  if (config.reach.min_shots > jet.max_shots) {
    add("reach.min_shots", "must be at most jet_learning.max_shots (the pairs kept)");
  }
  if (const std::string tracker = vision::validate(config.tracker); !tracker.empty()) {
    add("tracker", tracker);
  }
  return problems;
}

std::vector<std::string> validate(const ControlConfig& config) {
  return config::as_lines(validate_keys(config));
}

}  // namespace firetrack::control
