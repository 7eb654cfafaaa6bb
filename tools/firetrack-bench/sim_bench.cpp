// The simulator's renderer, one core: a visible and an IR frame of a fire
// at 35 m with the jet landing short of it and daylight distractors in
// view, with a plain copy of the same frame as the baseline; and the
// visible frame once the water has left its marks (wet ground, steam).

#include <benchmark/benchmark.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

#include "firetrack/geometry/angles.hpp"
#include "firetrack/geometry/ballistics.hpp"
#include "firetrack/geometry/localisation.hpp"
#include "firetrack/sim/scene_renderer.hpp"
#include "firetrack/sim/true_camera.hpp"

namespace {

using namespace firetrack;

// The layout of config/sim.toml: H = 25 m, L = 0.6 m, a 60 degree field,
// the camera 0.3 m below the outlet looking 6 degrees lower.
struct SimScene {
  explicit SimScene(cv::Size size)
      : truth(make_truth(size)),
        camera(sim::robot_as_believed(truth.kinematics().geometry()),
               sim::lens_of(truth.camera().intrinsics())) {
    const Eigen::Vector2d fire_m(25.0, 25.0);
    joints = {geometry::degrees_from_radians(std::atan2(fire_m.y(), fire_m.x())),
              geometry::degrees_from_radians(std::atan(fire_m.norm() / 25.0)) + 3.0};
    fires = {sim::RenderedFire{fire_m, 0.5, 1.0, 1.0, 0}};
    geometry::JetParameters parameters;
    parameters.pressure_mpa = 0.8;
    parameters.drag_per_m = 0.012;
    const geometry::JetBallistics ballistics(truth.kinematics(), parameters);
    jet.present = true;
    if (const auto landing = ballistics.trajectory(joints, 0.02, jet.trajectory_m)) {
      jet.landing_m = landing->ground_m;
    }
    distractors = {{sim::DistractorKind::sun_glare, 21.0, 27.0, 2.0},
                   {sim::DistractorKind::white_shirt, 28.0, 22.5, 1.8},
                   {sim::DistractorKind::car, 30.0, 29.0, 4.5},
                   {sim::DistractorKind::puddle, 22.0, 21.0, 2.5},
                   {sim::DistractorKind::hot_object, 27.5, 23.0, 0.8}};
    settings.size = size;
  }

  static geometry::GroundLocaliser make_truth(cv::Size size) {
    geometry::RobotGeometry robot;
    robot.height_m = 25.0;
    robot.link_m = 0.6;
    robot.camera_mount.offset_m = {0.0, 0.3, 0.0};
    robot.camera_mount.pitch_deg = -6.0;
    geometry::CameraIntrinsics in;
    in.fx_px = 0.5 * size.width / std::tan(geometry::radians_from_degrees(30.0));
    in.fy_px = in.fx_px;
    in.cx_px = 0.5 * (size.width - 1);
    in.cy_px = 0.5 * (size.height - 1);
    in.width_px = size.width;
    in.height_px = size.height;
    return geometry::GroundLocaliser(geometry::RobotKinematics(robot), geometry::CameraModel(in));
  }

  geometry::GroundLocaliser truth;  // for the jet's flight
  sim::TrueCamera camera;           // what the renderer draws through
  geometry::JointAngles joints;
  std::vector<sim::RenderedFire> fires;
  sim::RenderedJet jet;
  std::vector<sim::ScenarioDistractor> distractors;
  sim::RenderSettings settings;
};

// What a minute of water leaves: a soaked patch 8 m across about the
// landing, and a plume of 40 puffs rising over the fire.
void leave_water_marks(sim::RenderedJet& jet, const Eigen::Vector2d& fire_m) {
  jet.wet_ground.cell_m = 0.25;
  jet.wet_ground.origin_m = jet.landing_m - Eigen::Vector2d(4.0, 4.0);
  jet.wet_ground.wetness = cv::Mat(33, 33, CV_32F, cv::Scalar(1.0));
  for (int k = 0; k < 40; ++k) {
    const double rise_m = 0.3 + 0.3 * k;
    jet.steam.push_back({Eigen::Vector3d(fire_m.x() + 0.4 * rise_m, fire_m.y(), rise_m),
                         0.3 + 0.12 * rise_m * 1.1, 3.0 * std::exp(-0.25 * k), 0.25});
  }
}

void render_visible(benchmark::State& state, cv::Size size, bool water_marks = false) {
  cv::setNumThreads(1);
  SimScene scene(size);
  if (water_marks) {
    leave_water_marks(scene.jet, scene.fires[0].ground_m);
    scene.settings.steam_plume = true;
  }
  sim::SceneRenderer renderer(scene.settings, scene.distractors);
  cv::Mat frame;
  std::uint64_t frame_index = 0;
  // The first frame builds the camera's cached rays.
  renderer.render_visible({&scene.camera, scene.joints}, scene.fires, scene.jet, frame_index++,
                          frame);
  for (auto _ : state) {
    renderer.render_visible({&scene.camera, scene.joints}, scene.fires, scene.jet, frame_index++,
                            frame);
    benchmark::DoNotOptimize(frame.data);
    benchmark::ClobberMemory();
  }
}

void render_ir(benchmark::State& state, cv::Size size) {
  cv::setNumThreads(1);
  const SimScene scene(size);
  sim::SceneRenderer renderer(scene.settings, scene.distractors);
  cv::Mat frame;
  std::uint64_t frame_index = 0;
  renderer.render_ir({&scene.camera, scene.joints}, scene.fires, frame_index++, frame);
  for (auto _ : state) {
    renderer.render_ir({&scene.camera, scene.joints}, scene.fires, frame_index++, frame);
    benchmark::DoNotOptimize(frame.data);
    benchmark::ClobberMemory();
  }
}

// The baseline: copying one such frame.
void copy_frame(benchmark::State& state, cv::Size size, bool visible) {
  cv::setNumThreads(1);
  const SimScene scene(size);
  sim::SceneRenderer renderer(scene.settings, scene.distractors);
  cv::Mat frame;
  if (visible) {
    renderer.render_visible({&scene.camera, scene.joints}, scene.fires, scene.jet, 0, frame);
  } else {
    renderer.render_ir({&scene.camera, scene.joints}, scene.fires, 0, frame);
  }
  cv::Mat copy = frame.clone();
  for (auto _ : state) {
    frame.copyTo(copy);
    benchmark::DoNotOptimize(copy.data);
    benchmark::ClobberMemory();
  }
}

void BM_SimRenderVisible640x360(benchmark::State& state) { render_visible(state, {640, 360}); }
void BM_SimRenderIr640x360(benchmark::State& state) { render_ir(state, {640, 360}); }
void BM_SimRenderVisibleWaterMarks640x360(benchmark::State& state) {
  render_visible(state, {640, 360}, true);
}
void BM_SimRenderVisible1280x720(benchmark::State& state) { render_visible(state, {1280, 720}); }
void BM_SimRenderIr1280x720(benchmark::State& state) { render_ir(state, {1280, 720}); }
void BM_SimRenderBaselineCopyVisible640x360(benchmark::State& state) {
  copy_frame(state, {640, 360}, true);
}
void BM_SimRenderBaselineCopyIr640x360(benchmark::State& state) {
  copy_frame(state, {640, 360}, false);
}
void BM_SimRenderBaselineCopyVisible1280x720(benchmark::State& state) {
  copy_frame(state, {1280, 720}, true);
}
void BM_SimRenderBaselineCopyIr1280x720(benchmark::State& state) {
  copy_frame(state, {1280, 720}, false);
}

}  // namespace

BENCHMARK(BM_SimRenderBaselineCopyVisible640x360);
BENCHMARK(BM_SimRenderVisible640x360);
BENCHMARK(BM_SimRenderVisibleWaterMarks640x360);
BENCHMARK(BM_SimRenderBaselineCopyIr640x360);
BENCHMARK(BM_SimRenderIr640x360);
BENCHMARK(BM_SimRenderBaselineCopyVisible1280x720);
BENCHMARK(BM_SimRenderVisible1280x720);
BENCHMARK(BM_SimRenderBaselineCopyIr1280x720);
BENCHMARK(BM_SimRenderIr1280x720);
