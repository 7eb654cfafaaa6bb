#pragma once
// What the supervisor needs to know beyond the geometry: input wiring,
// timings, scan pattern, closed-loop gains and safe states. Plain values;
// app/ fills them from the configuration file's [control] and [io] tables.

#include <map>
#include <string>
#include <vector>

#include "firetrack/config/config_keys.hpp"
#include "firetrack/control/light_mode.hpp"
#include "firetrack/control/supervisor_state.hpp"
#include "firetrack/vision/flame_detector.hpp"
#include "firetrack/vision/flame_tracker.hpp"
#include "firetrack/vision/landing_detector.hpp"
#include "firetrack/vision/water_off_reference.hpp"

namespace firetrack::control {

// An input's wiring: the electrical level that means "asserted", and how
// long a change must last before it counts.
struct InputWiring {
  bool active_high = true;
  double debounce_s = 0.05;
};

enum class FireChoice { largest_first, nearest_first };

// Which scan ring first. The paper sweeps the inner ring, then the outer
// (its Fig 2); the outer ring holds most of the monitored area (all but the
// inner ring's disc), so sweeping it first finds most fires sooner.
enum class ScanOrder { inner_first, outer_first };

// Where a sweep turns back. at_sector_ends: at the sector's ends, and a
// first ring started part way is finished in the next round (the paper's
// sweep). after_dwell: where the ground at the sector's edge has been in
// view for the dwell (inside the end when the top speed leaves time to
// spare), and each ring is swept whole in its turn.
enum class ScanTurns { at_sector_ends, after_dwell };

struct ScanConfig {
  // Azimuth sector to sweep (joint 1, joint angles): walls may limit it.
  double azimuth_min_deg = -180.0;
  double azimuth_max_deg = 180.0;
  // Share of the camera's vertical field by which neighbouring rings overlap.
  double ring_overlap_fraction = 0.05;
  // Every ground point must stay in view for this many frames while the
  // camera sweeps past (the confirmation window, with a margin).
  int frames_in_view = 14;
  double max_speed_dps = 30.0;
  // The nearest ground range the scan must cover, m (0: down to the point
  // below the robot).
  double min_range_m = 0.0;
  ScanOrder order = ScanOrder::inner_first;
  ScanTurns turns = ScanTurns::at_sector_ends;
};

struct LocateConfig {
  // Frames to confirm a candidate once the axes have stopped.
  int max_confirm_frames = 20;
  FireChoice choice = FireChoice::largest_first;
  // A candidate within this distance of one already rejected (a steady hot
  // object, a fire outside the radius) does not stop the scan again, m.
  double ignore_radius_m = 2.0;
  // A candidate that did not confirm is tried again after this long: a
  // small fire may grow into a confirmed one, s.
  double retry_rejected_after_s = 30.0;
  // A fire localised beyond the monitoring radius by no more than a line
  // of sight this far off would move it counts as inside (radius_rule.hpp):
  // the installation errors commissioning leaves (0.3 deg on each joint and
  // the mounting) put a fire on a 65 m radius 1 to 2 m out, deg.
  double radius_tolerance_deg = 0.5;
  // Halt the sweep and wait for the axes to settle before turning to the
  // candidate's view; false turns straight from the sweep (the drives take
  // a new set-point while moving), which is sooner.
  bool stop_first = true;
};

struct CompensateConfig {
  double move_speed_dps = 30.0;
  // Both axes within this of their targets count as on aim, degrees.
  double on_target_tolerance_deg = 0.05;
  bool use_pump = true;
  double flow_confirm_timeout_s = 5.0;
  // A flow reading already there when the valve opens (the water of a
  // moment ago: a flow switch shows it for its release delay, and a valve
  // that was still stroking shut dips the flow as it opens again) confirms
  // the water only once it has dropped and come back, or after this long.
  double stale_flow_s = 2.0;
};

// How the closed loop judges the water it sees land. settled_window: after
// each aim change, wait the flight and a settling margin, then correct once
// from a window of landing points (the paper's way). launch_aim: every
// landing point is put down to the aim its water left the nozzle at (the
// joints one flight time before the frame), moved by the jet's slope to
// the aim now, and the loop corrects every launch_correction_period_s from
// the last launch_window_s of them: no wait for the water in the air (a
// Smith predictor), so a drift is followed with the flight's delay only.
enum class TrackLoop { settled_window, launch_aim };

struct TrackConfig {
  TrackLoop loop = TrackLoop::settled_window;
  // Share of the measured error corrected per step (below 1: the water's
  // time of flight delays every observation).
  double gain = 0.6;
  // launch_aim: the landing points taken (by capture time), the least time
  // between corrections, and the share corrected per correction.
  double launch_window_s = 1.0;
  double launch_correction_period_s = 0.5;
  double launch_gain = 0.5;
  // After an aim change, wait the predicted time of flight times this, plus
  // settle_margin_s, before the landing point counts as settled.
  double flight_time_factor = 1.2;
  double settle_margin_s = 0.6;
  // Landing points needed (after settling) for one correction, and the
  // spread they may show, m.
  int landing_samples = 5;
  double max_landing_spread_m = 1.5;
  // A landing point is the jet's when the detector traced the water from
  // its expected entry to a splash (vision::LandingStatus::landed), it lies
  // on the ground in view, and its bearing from the robot is within this of
  // the nozzle's azimuth (not checked within 2 m of the robot's axis, where
  // a bearing means nothing): never by its distance from where the jet
  // model expects it, which is widest when the model is most wrong, deg.
  double landing_azimuth_tolerance_deg = 15.0;
  // No correction for errors below this, m.
  double deadband_m = 0.1;
  // Follow a steady drift of the water (the pressure or the wind changing):
  // a line fitted over time to where the water lands against where the jet
  // model puts it, over the last few windows at nearly the same aim (within
  // drift_max_aim_change_deg of each other), extrapolated over the time the
  // next correction's water takes to land. A rate below min_drift_mps, or
  // not clear of the points' scatter, is taken as noise; at most
  // max_drift_mps is followed.
  bool follow_drift = true;
  double max_drift_mps = 0.5;
  double min_drift_mps = 0.05;
  double drift_max_aim_change_deg = 1.0;
  // Limits: per correction, and in total away from the open-loop aim, deg.
  double max_step_deg = 1.5;
  double max_total_correction_deg = 6.0;
  double correction_speed_dps = 5.0;
  // IR checks of the fire while spraying: period and frames per check.
  double ir_check_period_s = 3.0;
  int ir_check_frames = 5;
  // The flame absent on this many consecutive checks: soak.
  int absent_checks_to_soak = 2;
  // Open loop with the fire out of the camera's view, the IR checks cannot
  // see it: after this long, stop and turn the camera to the fire to look.
  double open_loop_check_after_s = 20.0;
  // The flame's base must lie within this distance of the fire being
  // sprayed to count as the same fire, m.
  double fire_match_radius_m = 3.0;
};

// The per-site first-shot correction learned from settled shots
// (control::AimMap, docs/aim-map.md).
struct AimMapConfig {
  bool enabled = true;
  double azimuth_bin_deg = 10.0;
  double range_bin_m = 5.0;
  // The map never moves the first shot further than this from the model's
  // aim: the bound on the correction's size in joint angles, which bounds
  // the angle between the two aims, deg.
  double max_correction_deg = 3.0;
  // A bin is used once this many shots taught it.
  int min_samples = 1;
  // The running mean's weight never falls below 1 / max_weight_samples.
  int max_weight_samples = 5;
};

// The real jet learned from settled landings (control::JetLearning,
// docs/algorithms.md "the jet fit").
struct JetLearningConfig {
  bool enabled = true;
  // The jet is fitted once this many pairs are kept: each is already the
  // median of a settled window of landing points (landing_samples).
  int min_shots = 1;
  // The newest this many pairs are kept and fitted.
  int max_shots = 24;
  // The values the fit may take. The coefficient is the exit speed over
  // Bernoulli's at the configured pressure, so it also takes up a supply
  // that gives more or less than configured, and may exceed 1.
  double drag_min_per_m = 0.002;
  double drag_max_per_m = 0.06;
  double velocity_coefficient_min = 0.6;
  double velocity_coefficient_max = 1.25;
};

// A fire beyond the fitted jet's reach, and water that does not reach the
// fire (docs/control.md).
enum class BeyondReach {
  report,   // marked out of reach, the water stopped on it, the other fires dealt with
  nearest,  // marked out of reach, the water kept on the nearest point the jet reaches
};

struct ReachConfig {
  BeyondReach beyond_reach = BeyondReach::report;
  // A fire is beyond reach once the jet was fitted to at least this many
  // pairs and its range exceeds the fitted reach by more than margin_m.
  // The first settled landing is often the only one: at the elevation a
  // far fire needs, the water may land out of the camera's view.
  int min_shots = 1;
  double margin_m = 1.0;
  // "nearest" aims this far inside the fitted reach, on the fire's bearing, m.
  double nearest_inside_m = 0.5;
  // Water on a fire that has not landed within reached_within_m of it this
  // long after the flow was first confirmed on it raises a warning (the
  // water stays on) until it does, or the fire is out or left; 0: never, s.
  double not_reached_warning_s = 45.0;
  double reached_within_m = 1.0;
  // The fault relay reports the warnings too (it drops while one lasts, as
  // in a fault): the panel's trouble input hears of them.
  bool warnings_on_fault_relay = true;
};

// Wetting an area fire whole (control::SprayPattern, docs/algorithms.md):
// every part of what burns needs its dose, and a splash held on the centre
// leaves the rim of a fire wider than it burning. Once the loop has the
// water on the fire, the water moves over the fire's seen extent as a front
// of stations, each covered across by alternating between points.
struct SweepConfig {
  bool enabled = true;
  // The radius about the aim point the water is taken to wet: this plus
  // wetted_radius_per_m for each metre of range (a splash grows with range:
  // about 0.8 m at 20 m and 1.7 m at 65 m in the paper's §6; taken smaller,
  // so that neighbouring points' water overlaps), m.
  double wetted_radius_m = 0.35;
  double wetted_radius_per_m = 0.018;
  // The fire's radius is the widest base the flame detector has seen of it
  // (at locate and at each IR check) over two, plus this (it grows, and the
  // width is seen through the flames), m.
  double extent_margin_m = 0.1;
  // A wider base than this is taken as this: a misread width must not send
  // the water over a whole yard, m.
  double max_fire_diameter_m = 8.0;
  // A fire of at most this many wetted radii is held at its centre: the
  // splash (larger than the wetted radius, and wandering) covers it nearly
  // whole, and a front would spread the same water thinner.
  double min_radius_share = 1.3;
  // At a station, the aim alternates between its points every dwell_s,
  // for about station_s in all; stations lie station_step_share of the
  // wetted radius apart along the line of sight.
  double dwell_s = 1.5;
  double station_s = 12.0;
  double station_step_share = 0.5;
};

// A commissioning sequence in maintenance mode (docs/commissioning-shots.md):
// each aim of azimuths x elevations in turn, the water on until the landing
// point settles, recorded for fit-compensation and taught to the aim map.
struct TestShotsConfig {
  bool enabled = false;
  // Joint commands (the joints' own angles), deg: every elevation at each
  // azimuth, in the order given.
  std::vector<double> azimuths_deg;
  std::vector<double> elevations_deg;
  // The valve stays open this long per shot, from its opening, s. The shot
  // records the last landing point that had settled in view by then; long
  // enough for the flow to be confirmed, the water to fly and the landing
  // window to fill (7.5 s was enough in the simulator out to 35 m).
  double spray_s = 10.0;
  // Valve closed between shots, so that the jet's tail has landed before
  // the next aim, s.
  double pause_s = 2.0;
  // firetrack-calibrate fit-compensation refuses a fit whose highest shot's
  // line of sight falls short of the monitoring radius's, atan(radius / H),
  // by more than this, deg: beyond the shots the slopes are a guess.
  double max_extrapolation_deg = 2.0;
};

struct SoakConfig {
  double soak_s = 10.0;
  double verify_s = 4.0;
};

// What the outputs and axes do when a fault strikes.
enum class SafeState {
  stop,              // valve closed, pump off, axes halted and holding
  stop_and_disable,  // valve closed, pump off, axes halted and then powered off
  keep_water,        // fail-operational: water already on a fire stays on at the held aim
};

struct FaultConfig {
  // No usable frame for this long is a camera stall: none delivered, or
  // only ones FrameCheck rejects.
  double camera_stall_s = 0.1;
  // After a filter request, it must have left its end position within
  // filter_leave_s and arrived within filter_travel_s.
  double filter_leave_s = 0.1;
  double filter_travel_s = 0.6;
  // Frames within this time after the filter arrived are not trusted.
  double filter_settle_s = 0.05;
  // While the valve is open, the flow switch may drop for at most this long.
  double flow_loss_s = 0.1;
  // The flow switch may still report water for at most this long after the
  // valve was commanded closed (or since the start, never opened): the
  // valve's stroke (2 s by default in the simulator), the flow switch's
  // release delay (0.5 s) and a margin (1 s). Longer: water_not_stopped.
  double water_stop_s = 3.5;
  // The safe state per fault (a fault reason); any fault not listed: stop.
  // keep_water is allowed only where the water can still be trusted to
  // go where it was aimed (fail_operational_allowed); with it, the water
  // stays on for at most fail_operational_max_s, and any other fault, the
  // alarm clearing or the flow dropping closes it.
  std::map<TransitionReason, SafeState> safe_state;
  double fail_operational_max_s = 60.0;
};

// Faults after which water may be kept on: the aim holds and the water
// still flows; only the watching has stopped.
bool fail_operational_allowed(TransitionReason fault);
SafeState safe_state_for(const FaultConfig& faults, TransitionReason fault);

// What an incident does when the alarm clears, and when the fires are out.
enum class AlarmClearedAction {
  stop,    // water off, back to idle at once
  finish,  // a fire being sprayed is put out (soak, verify) first, then idle
};
enum class AfterFiresOut {
  keep_scanning,  // scan for further fires for as long as the alarm lasts
  idle,  // after one full scan finds no further fire: idle until the alarm clears and is raised
         // again
};

struct IncidentConfig {
  AlarmClearedAction on_alarm_cleared = AlarmClearedAction::stop;
  AfterFiresOut after_fires_out = AfterFiresOut::keep_scanning;
};

struct ControlConfig {
  double frame_rate_hz = 25.0;  // the camera's, for scan speeds and timeouts
  InputWiring fire_alarm{true, 0.2};
  // E-stop wired fail-safe: a healthy (closed) circuit reads high, so an
  // open circuit or a cut wire means stop.
  InputWiring estop{false, 0.0};
  InputWiring water_flow{true, 0.05};
  bool valve_active_high = true;
  bool pump_active_high = true;
  bool relays_active_high = true;  // fire confirmed, spraying
  // The fault relay is energised while healthy (active low), so that a
  // controller that is dead, unpowered or cut off shows as a fault too.
  bool fault_relay_active_high = false;
  ScanConfig scan;
  LocateConfig locate;
  CompensateConfig compensate;
  TrackConfig track;
  SoakConfig soak;
  AimMapConfig aim_map;
  JetLearningConfig jet_learning;
  ReachConfig reach;
  SweepConfig sweep;
  TestShotsConfig test_shots;
  FaultConfig faults;
  IncidentConfig incident;
  LightConfig light;
  // The file's [illuminator], read beside [control] (as [vision] is).
  IlluminatorConfig illuminator;
  vision::FlameDetectorParams flame;
  vision::FlameTrackerParams tracker;
  vision::LandingDetectorParams jet;
  vision::WaterOffReferenceParams reference;
};

// The [control] tables (paths below [control]) and each key's descriptor:
// range, unit, doc; the defaults are the initialisers above. The config
// file's reader reads by them, and validate() checks by them.
const config::Tables<ControlConfig>& control_tables();

// Every problem with a configuration, each at its key below [control]:
// values outside their ranges (for a configuration built in code; the
// reader has refused those already), then the rules across keys. Empty
// when the configuration is usable.
std::vector<config::KeyProblem> validate_keys(const ControlConfig& config);
// The same as "key: message" lines.
std::vector<std::string> validate(const ControlConfig& config);

}  // namespace firetrack::control
