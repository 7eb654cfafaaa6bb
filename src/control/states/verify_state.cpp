// Verify: the water off, watch through the IR filter that the fire stays
// out; a flame that comes back is sprayed again. Out means no flame near
// the fire for verify_s on end: a far fire's flames, knocked down by the
// water, show in some frames only and may take long to confirm; seen on
// and off for four times verify_s, they are taken as the fire still there.

#include <algorithm>

#include "firetrack/control/states.hpp"
#include "frame_view.hpp"

namespace firetrack::control {

void VerifyState::enter(MissionContext& mission, hal::Timestamp now) {
  mission.stop_water();
  mission.request_filter(hal::FilterPosition::ir_in, now);
  mission.vision.flame_tracker.reset();
  // Look from where the camera sees the fire straight: at the spraying aim
  // it may lie outside the view or at its edge, where a far fire's flames
  // are cut off, and a flame out of view is not a flame gone.
  const Eigen::Vector2d target = mission.fires[mission.target_fire].ground_m;
  mission.command = mission.view_command(target);
  mission.move_axes(mission.command, mission.config.compensate.move_speed_dps);
}

std::optional<Next> VerifyState::step(MissionContext& mission, const Cycle& cycle) {
  const hal::Timestamp now = cycle.now;
  mission.request_filter(hal::FilterPosition::ir_in, now);
  KnownFire& fire = mission.fires[mission.target_fire];
  if (!looking_since_) {
    if (!mission.axes_settled()) return std::nullopt;
    looking_since_ = now;
  }
  const hal::Frame* frame = cycle.frame;
  if (frame && mission.trusted(*frame, hal::FilterPosition::ir_in) &&
      frame->captured >= *looking_since_) {
    const cv::Mat image = frame_view(*frame);
    mission.detect_flames(image, mission.status.joints);
    if (mission.vision.flames.verdict == vision::FrameVerdict::usable) {
      for (const vision::FlameCandidate& candidate : mission.vision.flames.candidates) {
        const auto ground = mission.fire_ground(candidate, mission.status.joints);
        if (ground &&
            (*ground - fire.ground_m).norm() <= mission.config.track.fire_match_radius_m) {
          flame_seen_at_ = frame->captured;
          break;
        }
      }
      mission.vision.flame_tracker.update(mission.vision.flames, image.size());
      for (const vision::TrackedFlame& flame : mission.vision.flame_tracker.flames()) {
        if (!flame.confirmed) continue;
        const auto ground = mission.fire_ground(flame.latest, mission.status.joints);
        if (ground &&
            (*ground - fire.ground_m).norm() <= mission.config.track.fire_match_radius_m) {
          return Next{CompensateState(mission.target_fire), TransitionReason::flame_reappeared, {}};
        }
      }
    }
  }
  const hal::Duration verify = hal::from_seconds(mission.config.soak.verify_s);
  const hal::Timestamp clear_since =
      flame_seen_at_ ? std::max(*looking_since_, *flame_seen_at_) : *looking_since_;
  if (flame_seen_at_ && now - *looking_since_ >= 4 * verify) {
    return Next{CompensateState(mission.target_fire), TransitionReason::flame_reappeared,
                "a flame near the fire on and off while verifying"};
  }
  if (now - clear_since >= verify) {
    fire.out = true;
    return Next{ScanState(ScanState::Start::after_fire_out), TransitionReason::fire_out, {}};
  }
  return std::nullopt;
}

}  // namespace firetrack::control
