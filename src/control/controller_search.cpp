// Finding a fire: idle (waiting for the alarm), scan (the paper's sweep),
// locate (stop, confirm, localise, choose).

#include <algorithm>
#include <cmath>
#include <sstream>

#include "firetrack/control/controller.hpp"
#include "firetrack/geometry/angles.hpp"
#include "firetrack/geometry/flame_base.hpp"
#include "frame_view.hpp"

namespace firetrack::control {
namespace {

std::string describe_point(const Eigen::Vector2d& point_m) {
  std::ostringstream text;
  text.precision(3);
  text << "(" << point_m.x() << ", " << point_m.y() << ") m";
  return text.str();
}

}  // namespace

void Controller::run_idle(hal::Timestamp now) {
  request_filter(hal::FilterPosition::ir_in, now);
  if (!status_.alarm) await_alarm_release_ = false;
  if (status_.alarm && !await_alarm_release_ &&
      transition(SupervisorState::scan, TransitionReason::alarm_raised)) {
    rings_since_fire_out_.reset();
    fires_.clear();
    ignored_m_.clear();
    enter_scan(false);
  }
}

bool Controller::ignored(const Eigen::Vector2d& ground_m) const {
  const hal::Timestamp now = devices_.clock.now();
  return std::any_of(ignored_m_.begin(), ignored_m_.end(), [&](const IgnoredPlace& place) {
    return now < place.until &&
           (place.ground_m - ground_m).norm() <= config_.locate.ignore_radius_m;
  });
}

geometry::JointAngles Controller::view_command(const Eigen::Vector2d& ground_m) const {
  // Turn so that the point lies on the image's centre column, where
  // localisation is exact.
  const geometry::RobotKinematics& kinematics = model_.localiser.kinematics();
  geometry::JointAngles geometric = kinematics.geometric_from_joint(status_.joints);
  geometric.theta1_deg = geometry::degrees_from_radians(std::atan2(ground_m.y(), ground_m.x()));
  // And raise or lower it so that the camera's axis (pitched against the
  // nozzle by its mounting) looks at the point: seen at an image edge, a
  // flame may be cut off and never confirm.
  const double line_of_sight_deg =
      geometry::degrees_from_radians(std::atan2(ground_m.norm(), kinematics.geometry().height_m));
  geometric.theta2_deg = line_of_sight_deg - kinematics.geometry().camera_mount.pitch_deg;
  geometry::JointAngles command = kinematics.joint_from_geometric(geometric);
  command.theta1_deg = std::clamp(command.theta1_deg, plan_.azimuth_min_deg, plan_.azimuth_max_deg);
  const geometry::AimLimits& limits = model_.aim_solver.limits();
  command.theta2_deg = std::clamp(command.theta2_deg, limits.joint2_min_deg, limits.joint2_max_deg);
  return command;
}

std::optional<Eigen::Vector2d> Controller::fire_ground(
    const vision::FlameCandidate& flame, const geometry::JointAngles& at_capture) const {
  const auto base = geometry::locate_flame_base(
      model_.localiser, {flame.bottom_px.x, flame.bottom_px.y}, flame.bbox_px.width, at_capture);
  if (!base) return std::nullopt;
  return base->centre_m;
}

void Controller::enter_scan(bool resume) {
  if (!resume) {
    ring_ = 0;
    // Sweep from where joint 1 is toward the nearer end of the sector: the
    // outer rings, which hold most of the area, start sooner. The part of
    // the first ring left behind is swept in the next round.
    sweep_forward_ = std::abs(azimuth_.position_deg - plan_.azimuth_max_deg) <=
                     std::abs(azimuth_.position_deg - plan_.azimuth_min_deg);
  }
  scan_phase_ = ScanPhase::positioning;
  const ScanRing& ring = plan_.rings[ring_];
  const double start_deg =
      std::clamp(azimuth_.position_deg, plan_.azimuth_min_deg, plan_.azimuth_max_deg);
  command_ = {start_deg, ring.theta2_joint_deg};
  move_axes(command_, config_.compensate.move_speed_dps);
  flame_tracker_.reset();
}

void Controller::run_scan(hal::Timestamp now, const hal::Frame* frame) {
  if (alarm_cleared_ends_incident()) return;
  request_filter(hal::FilterPosition::ir_in, now);
  const ScanRing& ring = plan_.rings[ring_];
  const double end_deg = sweep_forward_ ? plan_.azimuth_max_deg : plan_.azimuth_min_deg;
  if (scan_phase_ == ScanPhase::positioning) {
    if (axes_on(command_, 0.2)) {
      scan_phase_ = ScanPhase::sweeping;
      command_.theta1_deg = end_deg;
      devices_.azimuth.move_to(end_deg, ring.sweep_speed_dps);
    }
    return;
  }
  if (frame && trusted(*frame, hal::FilterPosition::ir_in)) {
    flame_detector_.detect(frame_view(*frame), flame_detection_);
    const geometry::JointAngles at_capture = joints_at(frame->captured);
    for (const vision::FlameCandidate& candidate : flame_detection_.candidates) {
      const auto ground = model_.localiser.ground_from_pixel(
          {candidate.bottom_px.x, candidate.bottom_px.y}, at_capture);
      if (!ground || ignored(*ground)) continue;
      if (transition(SupervisorState::locate, TransitionReason::flame_candidate,
                     "at " + describe_point(*ground))) {
        enter_locate(*ground);
      }
      return;
    }
  }
  if (axes_on(command_, 0.5)) {
    // This ring is done: the next one, sweeping back; after the outermost,
    // start again from the inside while the alarm lasts.
    ring_ = (ring_ + 1) % plan_.rings.size();
    sweep_forward_ = !sweep_forward_;
    if (rings_since_fire_out_ && ++*rings_since_fire_out_ > plan_.rings.size() &&
        config_.incident.after_fires_out == AfterFiresOut::idle &&
        transition(SupervisorState::idle, TransitionReason::fires_out,
                   "a full scan found no further fire")) {
      await_alarm_release_ = true;
      return;
    }
    enter_scan(true);
  }
}

void Controller::enter_locate(const Eigen::Vector2d& candidate_m) {
  candidate_m_ = candidate_m;
  locate_aimed_ = false;
  locate_frames_ = 0;
  halt_axes();
  flame_tracker_.reset();
}

void Controller::run_locate(hal::Timestamp now, const hal::Frame* frame) {
  if (alarm_cleared_ends_incident()) return;
  request_filter(hal::FilterPosition::ir_in, now);
  if (!locate_aimed_) {
    if (!azimuth_.settled || !elevation_.settled) return;
    command_ = view_command(candidate_m_);
    move_axes(command_, config_.compensate.move_speed_dps);
    locate_aimed_ = true;
    flame_tracker_.reset();
    return;
  }
  if (!axes_on(command_, 0.2) || !frame || !trusted(*frame, hal::FilterPosition::ir_in)) return;
  const cv::Mat image = frame_view(*frame);
  flame_detector_.detect(image, flame_detection_);
  if (flame_detection_.verdict != vision::FrameVerdict::usable) return;
  flame_tracker_.update(flame_detection_, image.size());
  ++locate_frames_;

  const vision::TrackedFlame* chosen = nullptr;
  std::optional<Eigen::Vector2d> chosen_m;
  for (const vision::TrackedFlame& flame : flame_tracker_.flames()) {
    if (!flame.confirmed) continue;
    const auto ground = fire_ground(flame.latest, status_.joints);
    if (!ground || ignored(*ground)) continue;
    const bool better = !chosen || (config_.locate.choice == FireChoice::largest_first
                                        ? flame.latest.area_px > chosen->latest.area_px
                                        : ground->norm() < chosen_m->norm());
    if (better) {
      chosen = &flame;
      chosen_m = *ground;
    }
  }
  if (!chosen) {
    if (locate_frames_ >= config_.locate.max_confirm_frames) {
      ignored_m_.push_back(
          {candidate_m_, now + hal::from_seconds(config_.locate.retry_rejected_after_s)});
      if (transition(SupervisorState::scan, TransitionReason::candidate_rejected,
                     "no confirmed flame near " + describe_point(candidate_m_))) {
        enter_scan(true);
      }
    }
    return;
  }
  KnownFire fire;
  fire.ground_m = *chosen_m;
  fire.confirmed_at = now;
  fire.inside_radius = chosen_m->norm() <= model_.aim_solver.limits().monitoring_radius_m;
  const geometry::AimSolution aim = model_.aim_solver.aim(*chosen_m, status_.joints.theta1_deg);
  fire.reachable = aim.reachable();
  fires_.push_back(fire);
  if (!fire.inside_radius || !fire.reachable) {
    // A fire that cannot be sprayed stays ignored for the whole incident.
    ignored_m_.push_back({*chosen_m, hal::Timestamp::max()});
    const TransitionReason reason = !fire.inside_radius ? TransitionReason::fire_outside_radius
                                                        : TransitionReason::fire_unreachable;
    if (transition(SupervisorState::scan, reason, "fire at " + describe_point(*chosen_m))) {
      enter_scan(true);
    }
    return;
  }
  if (transition(SupervisorState::compensate, TransitionReason::fire_confirmed,
                 "fire at " + describe_point(*chosen_m))) {
    enter_compensate(fires_.size() - 1, now);
  }
}

}  // namespace firetrack::control
