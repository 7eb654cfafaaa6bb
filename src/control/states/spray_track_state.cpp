// Spray-track: the video closed loop (paper §4) on the target fire, with a
// look through the IR filter now and then to see whether the flame is
// still there and where its base now is.

#include <algorithm>
#include <sstream>

#include "describe_point.hpp"
#include "firetrack/control/states.hpp"
#include "frame_view.hpp"

namespace firetrack::control {
namespace {

Eigen::Vector2d median_point(std::vector<Eigen::Vector2d> points) {
  const std::size_t middle = points.size() / 2;
  auto by = [&](int axis) {
    std::nth_element(points.begin(), points.begin() + static_cast<std::ptrdiff_t>(middle),
                     points.end(),
                     [axis](const auto& a, const auto& b) { return a[axis] < b[axis]; });
    return points[middle][axis];
  };
  const double x = by(0);
  return {x, by(1)};
}

}  // namespace

void SprayTrackState::enter(MissionContext& mission, hal::Timestamp now) {
  mission.aim_tracker.start(mission.command,
                            now + hal::from_seconds(mission.settle_after_flight_s()));
  phase_ = Phase::watching;
  next_ir_check_at_ = now + hal::from_seconds(mission.config.track.ir_check_period_s);
  absent_checks_ = 0;
  started_at_ = now;
}

std::optional<Next> SprayTrackState::step(MissionContext& mission, const Cycle& cycle) {
  if (phase_ == Phase::ir_check) return ir_check(mission, cycle);
  const hal::Timestamp now = cycle.now;
  const bool steady = mission.track_landing(now, cycle.frame);
  if (mission.mark_out_of_reach(now)) {
    const KnownFire& fire = mission.fires[mission.target_fire];
    std::ostringstream detail;
    detail.precision(3);
    detail << "fire at " << describe_point(fire.ground_m) << ", " << fire.ground_m.norm()
           << " m out; the jet reaches " << mission.jet_learning.reach_m() << " m";
    if (mission.config.reach.beyond_reach == BeyondReach::report) {
      // Water that cannot reach it is water taken from the other fires.
      mission.ignored.add(fire.ground_m, hal::Timestamp::max());
      mission.stop_water();
      mission.water.valve_opened_at.reset();
      mission.status.target_m.reset();
      mission.status.landing_m.reset();
      mission.status.landing_error_m.reset();
      return Next{ScanState(ScanState::Start::resume), TransitionReason::fire_out_of_reach,
                  detail.str()};
    }
    // "nearest": the water on the nearest point the jet reaches.
    mission.aim_water_target(now);
    return std::nullopt;
  }
  const bool fire_in_view =
      mission.model.localiser
          .pixel_from_ground(mission.fires[mission.target_fire].ground_m, mission.status.joints)
          .has_value();
  if (!fire_in_view) {
    // Blind: an IR check could only report the flame absent. Spray on the
    // open-loop aim for the configured time, then turn and look.
    if (now - started_at_ >= hal::from_seconds(mission.config.track.open_loop_check_after_s)) {
      return Next{VerifyState(), TransitionReason::open_loop_check,
                  "the fire is out of the camera's view at the aim"};
    }
    return std::nullopt;
  }
  if (now >= next_ir_check_at_ && steady) {
    phase_ = Phase::ir_check;
    ir_frames_ = 0;
    ir_hits_ = 0;
    ir_fire_m_.clear();
    ir_width_m_.clear();
    mission.request_filter(hal::FilterPosition::ir_in, now);
  }
  return std::nullopt;
}

std::optional<Next> SprayTrackState::ir_check(MissionContext& mission, const Cycle& cycle) {
  const hal::Timestamp now = cycle.now;
  const TrackConfig& track = mission.config.track;
  mission.request_filter(hal::FilterPosition::ir_in, now);
  const hal::Frame* frame = cycle.frame;
  if (!frame || !mission.trusted(*frame, hal::FilterPosition::ir_in)) return std::nullopt;
  const geometry::JointAngles at_capture = mission.joints_at(frame->captured);
  mission.detect_flames(frame_view(*frame), at_capture);
  if (mission.vision.flames.verdict != vision::FrameVerdict::usable) return std::nullopt;
  ++ir_frames_;
  KnownFire& fire = mission.fires[mission.target_fire];
  for (const vision::FlameCandidate& candidate : mission.vision.flames.candidates) {
    const auto base = mission.fire_base(candidate, at_capture);
    if (base && (base->centre_m - fire.ground_m).norm() <= track.fire_match_radius_m) {
      ++ir_hits_;
      ir_fire_m_.push_back(base->centre_m);
      ir_width_m_.push_back(base->width_m);
      break;
    }
  }
  if (ir_frames_ < track.ir_check_frames) return std::nullopt;
  if (ir_hits_ * 2 >= ir_frames_) {
    absent_checks_ = 0;
  } else if (++absent_checks_ >= track.absent_checks_to_soak) {
    return Next{SoakState(), TransitionReason::flame_absent, {}};
  }
  if (!ir_fire_m_.empty() && ir_hits_ * 2 >= ir_frames_) {
    // The flame's base as seen now: follow it slowly, since the water
    // hides part of the flame and shifts its base from frame to frame. Not
    // while the water moves over the fire as a front: what still burns lies
    // ahead of the front, and the front's path is laid about the fire.
    if (!mission.spray_pattern.active()) {
      fire.ground_m += 0.3 * (median_point(ir_fire_m_) - fire.ground_m);
      mission.status.target_m = fire.ground_m;
    }
    // A fire grown wider than its pattern covers: the pattern widens.
    std::nth_element(ir_width_m_.begin(), ir_width_m_.begin() + ir_width_m_.size() / 2,
                     ir_width_m_.end());
    mission.saw_fire_width(fire, ir_width_m_[ir_width_m_.size() / 2], now);
  }
  phase_ = Phase::watching;
  mission.request_filter(hal::FilterPosition::visible, now);
  next_ir_check_at_ = now + hal::from_seconds(track.ir_check_period_s);
  return std::nullopt;
}

}  // namespace firetrack::control
