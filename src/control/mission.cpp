// The mission context's shared behaviour: the devices as the states use
// them, the geometry they ask of the model, and the water's aim (the jet
// prediction and the closed loop's observation), which spray-track, soak
// and the test shots share.

#include "firetrack/control/mission.hpp"

#include <algorithm>
#include <cmath>

#include "firetrack/control/ground_down.hpp"
#include "firetrack/geometry/aim_correction.hpp"
#include "firetrack/geometry/angles.hpp"
#include "firetrack/geometry/flame_base.hpp"
#include "frame_view.hpp"

namespace firetrack::control {
namespace {

constexpr std::size_t kJointHistory = 32;
// 20 ms apart over 10 s: longer than any flight.
constexpr std::size_t kLaunchHistory = 500;
constexpr hal::Duration kLaunchHistorySpacing = std::chrono::milliseconds(20);
constexpr double kTrajectorySampleS = 0.01;
// Within this of the robot's axis a landing point's bearing means nothing.
constexpr double kBearingMinRangeM = 2.0;

double bearing_deg(const Eigen::Vector2d& ground_m) {
  return geometry::degrees_from_radians(std::atan2(ground_m.y(), ground_m.x()));
}

}  // namespace

void JointHistory::record(hal::Timestamp at, const geometry::JointAngles& joints) {
  if (last_kept_ && at - *last_kept_ < min_spacing_) return;
  last_kept_ = at;
  samples_[next_] = {at, joints};
  next_ = (next_ + 1) % samples_.size();
}

geometry::JointAngles JointHistory::at(hal::Timestamp captured,
                                       const geometry::JointAngles& fallback) const {
  // The latest sample at or before the capture: the axes moved on since.
  const Sample* best = nullptr;
  for (const Sample& sample : samples_) {
    if (sample.at <= captured && (!best || sample.at > best->at)) best = &sample;
  }
  return best ? best->joints : fallback;
}

bool IgnoredPlaces::contains(const Eigen::Vector2d& ground_m, hal::Timestamp now,
                             double radius_m) const {
  return std::any_of(places_.begin(), places_.end(), [&](const Place& place) {
    return now < place.until && (place.ground_m - ground_m).norm() <= radius_m;
  });
}

MissionContext::MissionContext(const ControlConfig& config_in, const ControlModel& model_in,
                               hal::Devices& devices_in, const ScanPlan& plan_in)
    : config(config_in),
      model(model_in),
      devices(devices_in),
      plan(plan_in),
      inputs{DebouncedInput(config_in.fire_alarm, false), DebouncedInput(config_in.estop, true),
             DebouncedInput(config_in.water_flow, false)},
      joint_history(kJointHistory),
      launch_history(kLaunchHistory, kLaunchHistorySpacing),
      vision{vision::FlameDetector(config_in.flame),
             vision::FlameTracker(config_in.tracker),
             vision::LandingPointDetector(config_in.jet,
                                          {model_in.localiser.camera().intrinsics().width_px,
                                           model_in.localiser.camera().intrinsics().height_px}),
             {},
             {}},
      landing_by_change(config_in.reference, model_in.localiser),
      aim_tracker(config_in.track),
      spray_pattern(config_in.sweep),
      aim_map(config_in.aim_map),
      jet_learning(config_in.jet_learning, model_in.jet, model_in.aim_solver.limits()),
      light(config_in.light, config_in.illuminator, devices_in.illuminator != nullptr) {}

void MissionContext::request_filter(hal::FilterPosition position, hal::Timestamp now, bool retry) {
  if (read.filter.requested == position && !read.filter.fault && !retry) return;
  filter_move.from = read.filter.position;
  filter_move.requested_at = now;
  devices.filter.request(position);
  read.filter = devices.filter.status();
}

bool MissionContext::trusted(const hal::Frame& frame, hal::FilterPosition wanted) const {
  return frame.filter == wanted && read.filter.position == wanted && !filter_move.requested_at &&
         frame.captured >=
             read.filter.settled_at + hal::from_seconds(config.faults.filter_settle_s);
}

geometry::JointAngles MissionContext::joints_at(hal::Timestamp captured) const {
  return joint_history.at(captured, status.joints);
}

void MissionContext::move_axes(const geometry::JointAngles& target, double speed_dps) {
  devices.azimuth.move_to(target.theta1_deg, speed_dps);
  devices.elevation.move_to(target.theta2_deg, speed_dps);
}

bool MissionContext::axes_on(const geometry::JointAngles& target, double tolerance_deg) const {
  return axes_settled() &&
         std::abs(read.azimuth.position_deg - target.theta1_deg) <= tolerance_deg &&
         std::abs(read.elevation.position_deg - target.theta2_deg) <= tolerance_deg;
}

void MissionContext::halt_axes() {
  devices.azimuth.halt();
  devices.elevation.halt();
}

void MissionContext::keep_water_off_frame(const hal::Frame* frame, hal::Timestamp now) {
  const bool visible = frame && frame->format != hal::PixelFormat::grey8 &&
                       trusted(*frame, hal::FilterPosition::visible);
  const cv::Mat view = visible ? frame_view(*frame) : cv::Mat();
  landing_by_change.offer(visible ? &view : nullptr,
                          visible ? joints_at(frame->captured) : status.joints,
                          !status.valve_open && !status.water_flow, now, settle_after_flight_s());
}

void MissionContext::open_water(hal::Timestamp now) {
  landing_by_change.valve_opening(status.landing_evidence);
  status.pump_on = config.compensate.use_pump;
  status.valve_open = true;
  water.valve_opened_at = now;
  water.confirmed = false;
  water.flow_at_opening = status.water_flow;
  water.flow_dropped_since_opening = false;
}

bool MissionContext::flow_confirms_opening(hal::Timestamp now) {
  if (!status.water_flow) {
    water.flow_dropped_since_opening = true;
    return false;
  }
  return !water.flow_at_opening || water.flow_dropped_since_opening ||
         (water.valve_opened_at &&
          now - *water.valve_opened_at >= hal::from_seconds(config.compensate.stale_flow_s));
}

void MissionContext::stop_water() {
  status.valve_open = false;
  status.pump_on = false;
  water.confirmed = false;
}

void MissionContext::forget_target() {
  status.target_m.reset();
  status.landing_m.reset();
  status.landing_error_m.reset();
}

void MissionContext::enter_safe_state() {
  stop_water();
  water.valve_opened_at.reset();
  forget_target();
  halt_axes();
  light.switch_off(status.cycle_at);
  status.illuminator_on = false;
  // Outputs now, not at the end of the cycle: the safe state must not wait.
  write_outputs();
}

void MissionContext::write_outputs() {
  const bool spraying = status.valve_open;
  const bool fire_confirmed = std::any_of(fires.begin(), fires.end(), [](const KnownFire& fire) {
    return fire.inside_radius && !fire.out;
  });
  failed_outputs.clear();
  const auto write = [this](hal::DigitalOut& output, bool high, const char* what) {
    if (output.write(high)) return;
    if (!failed_outputs.empty()) failed_outputs += "; ";
    failed_outputs += what;
    if (const std::string why = output.error(); !why.empty()) failed_outputs += " (" + why + ")";
  };
  write(devices.valve, status.valve_open == config.valve_active_high, "valve");
  write(devices.pump, status.pump_on == config.pump_active_high, "pump");
  write(devices.fire_confirmed_relay, fire_confirmed == config.relays_active_high,
        "fire-confirmed relay");
  write(devices.spraying_relay, spraying == config.relays_active_high, "spraying relay");
  // The fault relay is the panel's trouble input: a fault, and where so
  // configured a warning (the water not reaching the fire, a fire beyond
  // reach), which leaves the water on.
  const bool warning = config.reach.warnings_on_fault_relay &&
                       (status.water_not_reaching || status.fire_out_of_reach);
  write(devices.fault_relay,
        (status.state == SupervisorState::fault || warning) == config.fault_relay_active_high,
        "fault relay");
  // The illuminator last: its failure is not a fault (light_mode.hpp), the
  // view falls back to the flame alone.
  if (devices.illuminator != nullptr && config.illuminator.present && !light.illuminator_lost() &&
      !devices.illuminator->write(light.illuminator_on() == config.illuminator.active_high)) {
    light.illuminator_failed(status.cycle_at);
    status.illuminator_on = false;
    status.illuminator_failed =
        devices.illuminator->error().empty() ? "the write failed" : devices.illuminator->error();
  }
}

geometry::JointAngles MissionContext::view_command(const Eigen::Vector2d& ground_m) const {
  // Turn so that the point lies on the image's centre column, where
  // localisation is exact.
  const geometry::RobotKinematics& kinematics = model.localiser.kinematics();
  geometry::JointAngles geometric = kinematics.geometric_from_joint(status.joints);
  geometric.theta1_deg = geometry::degrees_from_radians(std::atan2(ground_m.y(), ground_m.x()));
  // And raise or lower it so that the camera's axis (pitched against the
  // nozzle by its mounting) looks at the point: seen at an image edge, a
  // flame may be cut off and never confirm.
  const double line_of_sight_deg =
      geometry::degrees_from_radians(std::atan2(ground_m.norm(), kinematics.geometry().height_m));
  geometric.theta2_deg = line_of_sight_deg - kinematics.geometry().camera_mount.pitch_deg;
  geometry::JointAngles joint = kinematics.joint_from_geometric(geometric);
  joint.theta1_deg = std::clamp(joint.theta1_deg, plan.azimuth_min_deg, plan.azimuth_max_deg);
  const geometry::AimLimits& limits = model.aim_solver.limits();
  joint.theta2_deg = std::clamp(joint.theta2_deg, limits.joint2_min_deg, limits.joint2_max_deg);
  return joint;
}

void MissionContext::detect_flames(const cv::Mat& image, const geometry::JointAngles& at_capture) {
  const GroundDown down(model.localiser, at_capture);
  vision.flame_detector.detect(image, vision.flames, &down);
}

std::optional<Eigen::Vector2d> MissionContext::fire_ground(
    const vision::FlameCandidate& flame, const geometry::JointAngles& at_capture) const {
  const auto base = fire_base(flame, at_capture);
  if (!base) return std::nullopt;
  return base->centre_m;
}

std::optional<geometry::FlameBaseEstimate> MissionContext::fire_base(
    const vision::FlameCandidate& flame, const geometry::JointAngles& at_capture) const {
  std::array<geometry::FlameBaseRow, vision::FlameCandidate::kMaxBaseRows> rows;
  const auto count = static_cast<std::size_t>(flame.base_row_count);
  for (std::size_t k = 0; k < count; ++k) {
    const vision::FlameCandidate::Row& row = flame.base_rows[k];
    rows[k] = {{row.left_px.x, row.left_px.y}, {row.right_px.x, row.right_px.y}};
  }
  const auto base = geometry::locate_flame_base(
      model.localiser, {flame.bottom_px.x, flame.bottom_px.y}, std::span(rows.data(), count),
      static_cast<std::size_t>(flame.base_band_rows), at_capture);
  if (!base) return std::nullopt;
  return *base;
}

void MissionContext::saw_fire_width(KnownFire& fire, double base_width_m, hal::Timestamp now) {
  if (!std::isfinite(base_width_m) || !(base_width_m > fire.base_width_m)) return;
  // The widest seen: as parts go out the flames narrow, but what was
  // burning is still to be kept wet until the whole is out.
  fire.base_width_m = std::min(base_width_m, config.sweep.max_fire_diameter_m);
  if (target_fire >= fires.size() || &fires[target_fire] != &fire || !spray_pattern.active()) {
    return;
  }
  // The widened path goes on from another point: the aim goes there too,
  // or every step after would start from a point the water is not at.
  const Eigen::Vector2d from_m = water_target_m();
  spray_pattern.widen(0.5 * fire.base_width_m + config.sweep.extent_margin_m, now);
  move_aim_between(from_m, water_target_m(), now);
}

Eigen::Vector2d MissionContext::within_radius(const Eigen::Vector2d& ground_m) const {
  const double radius_m = model.aim_solver.limits().monitoring_radius_m;
  const double range_m = ground_m.norm();
  if (range_m <= radius_m || !(range_m > 0.0)) return ground_m;
  return ground_m * (radius_m / range_m);
}

bool MissionContext::ignored_at(const Eigen::Vector2d& ground_m, hal::Timestamp now) const {
  return ignored.contains(ground_m, now, config.locate.ignore_radius_m);
}

double MissionContext::settle_after_flight_s() const {
  return config.track.flight_time_factor * jet.flight_time_s + config.track.settle_margin_s;
}

void MissionContext::predict_jet(const geometry::JointAngles& at_command, bool aiming_at_fire) {
  // Where the jet enters the image, how long the water flies and how fast
  // the range grows with elevation, from the controller's own jet model.
  std::vector<Eigen::Vector3d> points;
  jet.nozzle_px.reset();
  jet.landing_m.reset();
  const geometry::JetBallistics& jet_in_use = jet_learning.jet();
  const auto landing = jet_in_use.trajectory(at_command, kTrajectorySampleS, points);
  if (landing) {
    jet.landing_m = landing->ground_m;
    jet.flight_time_s = landing->flight_time_s;
    for (const Eigen::Vector3d& point : points) {
      const auto projection = model.localiser.project(point, at_command);
      if (projection && projection->visible) {
        jet.nozzle_px = projection->pixel_px;
        break;
      }
    }
  }
  predicted_with_ = jet_in_use.parameters();
  predicted_with_revision_ = jet_learning.revision();
  if (const auto slope = jet_in_use.range_slope_m_per_deg(at_command); slope && *slope > 0.0) {
    jet.range_slope_m_per_deg = *slope;
  }
  // The closed loop needs the fire and the landing point in view at once;
  // where they cannot be, aim open loop rather than chase nothing.
  const bool with_fire = aiming_at_fire && target_fire < fires.size();
  const bool fire_in_view =
      !with_fire ||
      model.localiser.pixel_from_ground(fires[target_fire].ground_m, at_command).has_value();
  const bool landing_in_view =
      landing && model.localiser.pixel_from_ground(landing->ground_m, at_command).has_value();
  status.open_loop = !fire_in_view || !landing_in_view || !jet.nozzle_px;
}

void MissionContext::aim_at(const geometry::JointAngles& at_command, double speed_dps,
                            hal::Timestamp now) {
  const double travel_deg = std::max(std::abs(at_command.theta1_deg - status.joints.theta1_deg),
                                     std::abs(at_command.theta2_deg - status.joints.theta2_deg));
  command = at_command;
  aim_learned = false;
  move_axes(command, speed_dps);
  // The drift's offsets were taken against the jet that made the last
  // prediction; where a refit has changed it since, they are moved by how
  // far the new jet's prediction lies from the old one's at this command.
  std::optional<Eigen::Vector2d> old_jet_landing_m;
  if (predicted_with_ && predicted_with_revision_ != jet_learning.revision()) {
    if (const auto landing =
            geometry::JetBallistics(jet_learning.jet().kinematics(), *predicted_with_)
                .landing(command)) {
      old_jet_landing_m = landing->ground_m;
    }
  }
  predict_jet(command, true);
  if (old_jet_landing_m && jet.landing_m) {
    aim_tracker.shift_drift_offsets(*old_jet_landing_m - *jet.landing_m);
  }
  aim_tracker.aim_changed(now, travel_deg / speed_dps + settle_after_flight_s());
}

void MissionContext::observe_landing(const hal::Frame& frame) {
  if (!jet.nozzle_px) return;
  const geometry::JointAngles at_capture = joints_at(frame.captured);
  const cv::Point2d nozzle_px(jet.nozzle_px->x(), jet.nozzle_px->y());
  // By change against the water-off reference where one holds for this
  // view; from the single image where none does.
  // Where the change shows no landing (its splash in ground the turned
  // reference did not see, or hidden in the change of a resampled view),
  // the single image may still: it is tried as well.
  LandingEvidence& evidence = status.landing_evidence;
  std::optional<cv::Point2d> expected_landing_px;
  if (jet.landing_m) {
    if (const auto pixel = model.localiser.pixel_from_ground(*jet.landing_m, at_capture)) {
      expected_landing_px = cv::Point2d(pixel->x(), pixel->y());
    }
  }
  // Not while lit at night: the fire's own light flickers on the ground
  // about it, and that change is taken into the splash (docs/vision.md,
  // "Night": 0.48 to 0.72 m off at the median where the single image in the
  // lit view is 0.13 to 0.18 m).
  const bool by_reference =
      !light.illuminator_on() &&
      landing_by_change.judge(frame_view(frame), at_capture, nozzle_px, command, vision.jet,
                              evidence, expected_landing_px);
  if (by_reference && vision.jet.found) {
    evidence.method = LandingMethod::water_off_reference;
    ++evidence.frames_by_reference;
  } else {
    if (by_reference) ++evidence.frames_reference_found_none;
    vision.landing_detector.detect(frame_view(frame), nozzle_px, vision.jet);
    evidence.method = LandingMethod::single_image;
    ++evidence.frames_by_single_image;
  }
  // The image's evidence, not the model's: water traced from where the jet
  // enters the image to a splash that passed its checks (or to the splash
  // in the change against the reference) ...
  if (!vision.jet.found || vision.jet.status != vision::LandingStatus::landed) return;
  // ... on the ground in view ...
  const auto landing = model.localiser.ground_from_pixel(
      {vision.jet.landing_px.x, vision.jet.landing_px.y}, at_capture);
  if (!landing || !landing->allFinite()) return;
  // ... and in front of the nozzle, along its azimuth. How far from the
  // model's prediction it lies says nothing: that is widest exactly when
  // the model is most wrong. The settling rule (AimTracker) then wants a
  // window of these to agree.
  if (landing->norm() >= kBearingMinRangeM) {
    const double azimuth_deg =
        model.localiser.kinematics().geometric_from_joint(at_capture).theta1_deg;
    if (std::abs(geometry::wrap_degrees(bearing_deg(*landing) - azimuth_deg)) >
        config.track.landing_azimuth_tolerance_deg) {
      return;
    }
  }
  status.landing_m = *landing;
  aim_tracker.add_landing(*landing, frame.captured);
  if (config.track.loop == TrackLoop::launch_aim) {
    // Its water left one flight before the frame: at the joints then.
    const hal::Timestamp launched = frame.captured - hal::from_seconds(jet.flight_time_s);
    aim_tracker.add_launched_landing(*landing, frame.captured, launched,
                                     launch_history.at(launched, at_capture),
                                     jet.range_slope_m_per_deg);
  }
}

bool MissionContext::track_landing(hal::Timestamp now, const hal::Frame* frame) {
  if (light.mode() == ViewMode::flame_only) {
    // Lit but blind: the lit view is still judged, and a landing found in
    // it gives the loop back.
    if (light.illuminator_on()) look_while_blind(now, frame);
    return track_flame_only(now);
  }
  request_filter(hal::FilterPosition::visible, now);
  const bool steady = axes_on(command, config.compensate.on_target_tolerance_deg);
  if (!frame || !steady || !trusted(*frame, hal::FilterPosition::visible)) return steady;
  observe_landing(*frame);
  if (light.illuminator_on()) {
    light.landing_search(landing_seen(), now, config.light.blind_after_s + settle_after_flight_s());
  }
  KnownFire& fire = fires[target_fire];
  const std::optional<Eigen::Vector2d> settled = aim_tracker.current_landing(command);
  bool jet_changed = false;
  if (settled) {
    // Against where the water is meant to be now: the fire, or the spray
    // pattern's point on it.
    const double error_m = (water_target_m() - *settled).norm();
    status.landing_error_m = error_m;
    last_settled_landing_m = *settled;
    if (error_m <= config.reach.reached_within_m) fire.unreached_water_since.reset();
    // Every settled aim teaches once, however far from the fire it landed:
    // the pair is exact where the water went. What reaches this far is the
    // image's evidence (observe_landing) agreed over a window; the jet's
    // bounds and the map's cap what a wrong one can do.
    const bool launch_loop = config.track.loop == TrackLoop::launch_aim;
    if (launch_loop ? !learned_at || now - *learned_at >= hal::from_seconds(settle_after_flight_s())
                    : !aim_learned) {
      jet_changed = learn_from_landing(*settled);
      aim_learned = true;
      learned_at = now;
    }
  }
  if (!jet_changed && !status.open_loop && step_spray_pattern(now, settled)) return steady;
  const Eigen::Vector2d target = water_target_m();
  // A new jet applies from the next aim on (aim_at predicts with it): the
  // loop's prediction, slope and drift offsets for this aim stay those it
  // was set with, so that a refit's small change is not taken for a move of
  // the water. Where the new jet asks for more than a step, the next aim is
  // now.
  if (jet_changed && !status.open_loop && reaim_with_learned_jet(now, *settled)) return steady;
  if (!status.open_loop) {
    // The next correction's water is measured after the move, the flight
    // and the settling margin: the lead over which a drift is extrapolated.
    std::optional<DriftReference> drift;
    if (jet.landing_m) drift = DriftReference{*jet.landing_m, now, settle_after_flight_s()};
    if (const auto step = aim_tracker.correction(target, jet.range_slope_m_per_deg, drift)) {
      aim_at(step->command, config.track.correction_speed_dps, now);
      status.corrections = aim_tracker.corrections();
    }
  }
  return steady;
}

bool MissionContext::reaim_with_learned_jet(hal::Timestamp now,
                                            const Eigen::Vector2d& settled_landing_m,
                                            bool even_within_a_step) {
  // A Newton step on the learned jet's whole range curve rather than its
  // slope here: from the command that put the water at the settled landing
  // to the one that puts it at the target, by how much more joint 2 the
  // learned jet needs for the one range than for the other. Eq 9 and the
  // aim map do not enter: the evidence of this window is nearer the truth
  // than either.
  const Eigen::Vector2d target = water_target_m();
  const geometry::JetRangeTable& table = jet_learning.range_table();
  const auto from_deg = table.theta2_for_range_deg(settled_landing_m.norm());
  const auto to_deg = target.norm() > table.reach_m() ? std::optional(table.reach_theta2_deg())
                                                      : table.theta2_for_range_deg(target.norm());
  if (!from_deg || !to_deg) return false;
  const geometry::AimLimits& limits = model.aim_solver.limits();
  geometry::JointAngles next = command;
  next.theta2_deg = std::clamp(command.theta2_deg + *to_deg - *from_deg, limits.joint2_min_deg,
                               limits.joint2_max_deg);
  if (!even_within_a_step &&
      std::abs(next.theta2_deg - command.theta2_deg) <= config.track.max_step_deg) {
    return false;
  }
  // The azimuth is not the jet's: correct this window's error as a step of
  // the loop would.
  if (const auto step = geometry::correction_from_ground_error(target, settled_landing_m,
                                                               jet.range_slope_m_per_deg)) {
    next.theta1_deg += std::clamp(config.track.gain * step->delta_theta1_deg,
                                  -config.track.max_step_deg, config.track.max_step_deg);
  }
  aim_at(next, config.track.correction_speed_dps, now);
  aim_tracker.rebase(next);
  status.corrections = aim_tracker.corrections();
  return true;
}

WaterAim MissionContext::aim_for(const Eigen::Vector2d& target_m, double current_theta1_deg,
                                 bool with_map) const {
  WaterAim aim;
  aim.solution = model.aim_solver.aim(target_m, current_theta1_deg);
  if (aim.solution.failure) return aim;
  // Eq 9 was fitted to the configured jet: joint 2 needs what the jet in
  // use needs at this range over what the configured one does.
  const double range_m = target_m.norm();
  if (const auto correction = jet_learning.elevation_correction_deg(range_m)) {
    aim.solution.command.theta2_deg += *correction;
  } else if (range_m > jet_learning.reach_m()) {
    // Beyond what the jet in use reaches: its farthest, on the bearing.
    aim.beyond_reach = true;
    aim.solution.command.theta2_deg = jet_learning.range_table().reach_theta2_deg();
  } else if (const auto learned = jet_learning.range_table().theta2_for_range_deg(range_m);
             learned && jet_learning.fitted()) {
    // Beyond the configured jet's reach but not the learned one's.
    aim.solution.command.theta2_deg = *learned;
  }
  // (Nearer than either table's lowest command lands: eq 9 alone.)
  if (with_map && !aim.beyond_reach) {
    const geometry::JointAngles learned = aim_map.lookup(target_m);
    aim.solution.command.theta1_deg += learned.theta1_deg;
    aim.solution.command.theta2_deg += learned.theta2_deg;
  }
  return aim;
}

Eigen::Vector2d MissionContext::water_target_m() const {
  const KnownFire& fire = fires[target_fire];
  if (!fire.out_of_reach || config.reach.beyond_reach != BeyondReach::nearest ||
      fire.ground_m.norm() <= 0.0) {
    return within_radius(fire.ground_m + spray_pattern.offset_m());
  }
  // The nearest point the jet reaches: on the fire's bearing, just inside
  // the reach.
  const double range_m =
      std::clamp(jet_learning.reach_m() - config.reach.nearest_inside_m, 0.0, fire.ground_m.norm());
  return fire.ground_m.normalized() * range_m;
}

void MissionContext::aim_water_target(hal::Timestamp now) {
  if (last_settled_landing_m && reaim_with_learned_jet(now, *last_settled_landing_m, true)) return;
  const WaterAim aim = aim_for(water_target_m(), command.theta1_deg);
  if (aim.solution.failure) return;
  geometry::JointAngles next = aim.solution.command;
  next.theta1_deg = command.theta1_deg;
  aim_at(next, config.track.correction_speed_dps, now);
  aim_tracker.rebase(next);
  status.corrections = aim_tracker.corrections();
}

bool MissionContext::step_spray_pattern(hal::Timestamp now,
                                        const std::optional<Eigen::Vector2d>& settled) {
  if (target_fire >= fires.size()) return false;
  const KnownFire& fire = fires[target_fire];
  if (fire.out_of_reach) {
    spray_pattern.reset();
    return false;
  }
  const Eigen::Vector2d from_m = water_target_m();
  if (!spray_pattern.active()) {
    // Only once the loop has the water on the fire: a pattern about a
    // splash still metres off would only slow the loop down.
    if (!settled || (fire.ground_m - *settled).norm() >
                        wetted_radius_at_m(config.sweep, fire.ground_m.norm())) {
      return false;
    }
    if (!spray_pattern.start(0.5 * fire.base_width_m + config.sweep.extent_margin_m, fire.ground_m,
                             now)) {
      return false;
    }
  } else {
    // The path's first point lets the loop measure once a round: the
    // flight, its settling and a window of landing points.
    const double measure_dwell_s =
        settle_after_flight_s() + config.track.landing_samples / config.frame_rate_hz + 0.5;
    if (!spray_pattern.due(now, measure_dwell_s)) return false;
    spray_pattern.next(now);
  }
  return move_aim_between(from_m, water_target_m(), now);
}

bool MissionContext::move_aim_between(const Eigen::Vector2d& from_m, const Eigen::Vector2d& to_m,
                                      hal::Timestamp now) {
  // From one point to the next as a step of the loop would move a landing
  // from the one to the other, all of it: the loop's own error is what it
  // measures at each point.
  const auto step = geometry::correction_from_ground_error(to_m, from_m, jet.range_slope_m_per_deg);
  if (!step) return false;
  geometry::JointAngles next = command;
  next.theta1_deg += step->delta_theta1_deg;
  next.theta2_deg += step->delta_theta2_deg;
  const geometry::AimLimits& limits = model.aim_solver.limits();
  next.theta2_deg = std::clamp(next.theta2_deg, limits.joint2_min_deg, limits.joint2_max_deg);
  aim_at(next, config.track.correction_speed_dps, now);
  aim_tracker.move_by({next.theta1_deg - aim_tracker.command().theta1_deg,
                       next.theta2_deg - aim_tracker.command().theta2_deg});
  return true;
}

bool MissionContext::beyond_reach(const Eigen::Vector2d& ground_m) const {
  if (!jet_learning.fitted() ||
      static_cast<int>(jet_learning.shots().size()) < config.reach.min_shots) {
    return false;
  }
  return ground_m.norm() > jet_learning.reach_m() + config.reach.margin_m;
}

bool MissionContext::mark_out_of_reach(hal::Timestamp now) {
  if (target_fire >= fires.size()) return false;
  KnownFire& fire = fires[target_fire];
  if (fire.out_of_reach || !beyond_reach(fire.ground_m)) return false;
  fire.out_of_reach = true;
  fire.out_of_reach_at = now;
  fire.reachable = false;
  return true;
}

bool MissionContext::learn_from_landing(const Eigen::Vector2d& settled_landing_m) {
  const JetLearning before = jet_learning;
  const bool changed = jet_learning.learn(command, settled_landing_m);
  if (changed && !aim_map.empty()) {
    // The map holds what the aim (with the jet then in use) lacked: re-based
    // on the new jet, each bin keeps the command it learned, now as what
    // the new jet's aim lacks; a bin the new jet cannot place is dropped.
    aim_map.rebase([&](const Eigen::Vector2d& centre_m) -> std::optional<geometry::JointAngles> {
      const auto was = before.elevation_correction_deg(centre_m.norm());
      const auto now_deg = jet_learning.elevation_correction_deg(centre_m.norm());
      if (!was || !now_deg) return std::nullopt;
      return geometry::JointAngles{0.0, *now_deg - *was};
    });
  }
  teach_aim_map(settled_landing_m);
  return changed;
}

void MissionContext::teach_aim_map(const Eigen::Vector2d& settled_landing_m) {
  // The pair (command, observed landing point): what the aim for that very
  // point (the model's, with the jet in use) lacks is the correction the
  // site needs there. Taken at the landing point rather than the fire, it
  // holds however far the loop still is from the fire, and for test shots
  // aimed at no fire at all.
  const WaterAim aim = aim_for(settled_landing_m, command.theta1_deg, false);
  if (aim.solution.failure || aim.beyond_reach) return;
  aim_map.learn(settled_landing_m, {command.theta1_deg - aim.solution.command.theta1_deg,
                                    command.theta2_deg - aim.solution.command.theta2_deg});
}

void MissionContext::update_status(hal::Timestamp now, bool in_incident) {
  status.fire_out_of_reach =
      in_incident && std::any_of(fires.begin(), fires.end(), [](const KnownFire& fire) {
        return fire.out_of_reach && !fire.out;
      });
  // While a fire is dealt with (an open-loop check's look included), not
  // only while the valve is open at this instant.
  bool not_reaching = false;
  const double warning_s = config.reach.not_reached_warning_s;
  const SupervisorState state = status.state;
  if (warning_s > 0.0 && target_fire < fires.size() &&
      (state == SupervisorState::compensate || state == SupervisorState::spray_track ||
       state == SupervisorState::soak || state == SupervisorState::verify)) {
    const KnownFire& fire = fires[target_fire];
    not_reaching = !fire.out && fire.unreached_water_since &&
                   now - *fire.unreached_water_since >= hal::from_seconds(warning_s);
  }
  status.water_not_reaching = not_reaching;
  status.spray_offset_m = spray_pattern.offset_m();
  const geometry::JetParameters& jet_in_use = jet_learning.jet().parameters();
  status.jet.fitted = jet_learning.fitted();
  status.jet.drag_per_m = jet_in_use.drag_per_m;
  status.jet.nozzle_velocity_coefficient = jet_in_use.nozzle_velocity_coefficient;
  status.jet.reach_m = jet_learning.reach_m();
  status.jet.shots = jet_learning.shots().size();
  status.jet.rms_residual_m = jet_learning.fit() ? jet_learning.fit()->rms_residual_m : 0.0;
}

}  // namespace firetrack::control
