// Verify: the water off, watch through the IR filter that the fire stays
// out; a flame that comes back is sprayed again.

#include "firetrack/control/states.hpp"
#include "frame_view.hpp"

namespace firetrack::control {

void VerifyState::enter(MissionContext& mission, hal::Timestamp now) {
  mission.stop_water();
  mission.request_filter(hal::FilterPosition::ir_in, now);
  mission.vision.flame_tracker.reset();
  // Look from where the camera sees the fire: at the spraying aim it may
  // lie outside the view, and a flame out of view is not a flame gone.
  const Eigen::Vector2d target = mission.fires[mission.target_fire].ground_m;
  if (!mission.model.localiser.pixel_from_ground(target, mission.status.joints)) {
    mission.command = mission.view_command(target);
    mission.move_axes(mission.command, mission.config.compensate.move_speed_dps);
  }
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
    mission.vision.flame_detector.detect(image, mission.vision.flames);
    if (mission.vision.flames.verdict == vision::FrameVerdict::usable) {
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
  if (now - *looking_since_ >= hal::from_seconds(mission.config.soak.verify_s)) {
    fire.out = true;
    return Next{ScanState(ScanState::Start::after_fire_out), TransitionReason::fire_out, {}};
  }
  return std::nullopt;
}

}  // namespace firetrack::control
