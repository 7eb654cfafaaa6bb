#include "evaluate_reference.hpp"

#include "evaluate_draws.hpp"
#include "firetrack/control/landing_by_change.hpp"
#include "firetrack/geometry/localisation.hpp"
#include "firetrack/sim/true_camera.hpp"

namespace firetrack::tools {
namespace {

// The controller's frames come 25 a second.
constexpr double kFramePeriodS = 0.04;
// A still axis holds within its settle window, 2 encoder steps of 0.001 deg
// (src/sim/sim_axis.cpp); the jitter drawn here is five times that, which
// a mast swaying in the wind or the pump's start may well give.
constexpr double kStillJitterDeg = 0.01;
// Auto exposure still settling over the frames kept: each frame's gain
// within this share of the renderer's metered one (a real camera's
// exposure loop hunts by a percent or two on a scene that changes only by
// noise and flicker).
constexpr double kExposureDrift = 0.02;
// The water-off frames' renderer indices lie apart from every water-on
// frame's (fresh noise and flicker; the ground is the scene's own).
constexpr std::uint64_t kWaterOffFrameIndex = 1ULL << 40;
constexpr std::uint64_t kDrawStream = 0x5EF0'0FF0ULL;

geometry::GroundLocaliser believed_localiser(const sim::StillJetScene& scene) {
  // The controller's calibrated camera: the lens as it is (a site
  // calibrates its lens), on the robot as it believes it is installed.
  const sim::TrueLens lens = sim::true_lens(scene.scenario.camera);
  geometry::CameraIntrinsics intrinsics;
  intrinsics.fx_px = lens.camera_matrix(0, 0);
  intrinsics.fy_px = lens.camera_matrix(1, 1);
  intrinsics.cx_px = lens.camera_matrix(0, 2);
  intrinsics.cy_px = lens.camera_matrix(1, 2);
  intrinsics.distortion = {lens.distortion[0], lens.distortion[1], lens.distortion[2],
                           lens.distortion[3], lens.distortion[4]};
  intrinsics.width_px = lens.size.width;
  intrinsics.height_px = lens.size.height;
  return geometry::GroundLocaliser(geometry::RobotKinematics(scene.believed_robot),
                                   geometry::CameraModel(intrinsics));
}

}  // namespace

ReferenceJudgement judge_by_reference(const sim::StillJetScene& scene, int frames,
                                      std::uint64_t draw_seed, std::uint64_t index,
                                      const cv::Mat& frame, const cv::Point2d& nozzle_px,
                                      sim::StillJetRenderer& renderer) {
  ReferenceJudgement out;
  const geometry::GroundLocaliser localiser = believed_localiser(scene);
  vision::WaterOffReferenceParams params;
  params.frames = frames;
  control::LandingByChange by_change(params, localiser);

  Draws draw(draw_seed ^ kDrawStream, index);
  sim::StillJetScene water_off = scene;
  water_off.water_on = false;
  // Kept only while the axes are still (the loop measures with them on
  // their aim): no smear, no rolling-shutter skew.
  water_off.theta1_speed_dps = 0.0;
  water_off.theta2_speed_dps = 0.0;
  cv::Mat kept;
  for (int k = 0; k < frames; ++k) {
    water_off.joints = {scene.joints.theta1_deg + draw.uniform(-kStillJitterDeg, kStillJitterDeg),
                        scene.joints.theta2_deg + draw.uniform(-kStillJitterDeg, kStillJitterDeg)};
    renderer.render(water_off, kWaterOffFrameIndex + index * 64 + static_cast<std::uint64_t>(k),
                    kept);
    if (scene.render.chain.auto_exposure) {
      kept.convertTo(kept, -1, 1.0 + draw.uniform(-kExposureDrift, kExposureDrift));
    }
    const auto now = hal::Timestamp(hal::from_seconds(kFramePeriodS * k));
    by_change.offer(&kept, water_off.joints, true, now, 0.0);
  }
  control::LandingEvidence evidence;
  by_change.valve_opening(evidence);
  out.reference_valid =
      by_change.judge(frame, scene.joints, nozzle_px, scene.joints, out.detection, evidence);
  return out;
}

}  // namespace firetrack::tools
