// Localisation and aiming: the geometry a control cycle runs per frame.

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "firetrack/app/config/config.hpp"
#include "firetrack/app/wiring/geometry_model.hpp"

namespace {

using firetrack::app::FiretrackConfig;
using firetrack::app::GeometryModel;
using firetrack::geometry::JointAngles;

// The paper's installation (H = 25 m), with or without lens distortion.
FiretrackConfig bench_config(bool with_distortion) {
  FiretrackConfig config;
  config.robot.height_m = 25.0;
  config.robot.link_m = 0.6;
  config.robot.camera_mount.offset_m = {0.02, -0.1, 0.0};
  config.robot.camera_mount.pitch_deg = -1.0;
  config.limits.monitoring_radius_m = 65.0;
  config.limits.joint2_max_deg = 120.0;
  config.camera = {1111.1, 1111.1, 639.5, 359.5, {}, 1280, 720};
  if (with_distortion) config.camera.distortion = {-0.12, 0.03, 0.0005, -0.0003, 0.0};
  config.compensation_breakpoints_deg = {0.0, 35.0, 50.0, 55.0, 60.0, 65.0};
  config.compensation_slopes = {0.0985, 0.2086, 0.4268, 0.2222, 1.2166};
  config.jet.pressure_mpa = 0.8;
  config.jet.drag_per_m = 0.012;
  return config;
}

// Pixels spread over the image's lower two thirds, where the ground is.
std::vector<Eigen::Vector2d> sample_pixels() {
  std::vector<Eigen::Vector2d> pixels;
  for (int row = 0; row < 8; ++row) {
    for (int column = 0; column < 8; ++column) {
      pixels.emplace_back(40.0 + column * 170.0, 250.0 + row * 60.0);
    }
  }
  return pixels;
}

void localise(benchmark::State& state, bool with_distortion) {
  const GeometryModel model(bench_config(with_distortion));
  const std::vector<Eigen::Vector2d> pixels = sample_pixels();
  const JointAngles scan_stop{48.0, 55.0};
  std::size_t index = 0;
  for (auto _ : state) {
    auto ground = model.localiser.ground_from_pixel(pixels[index], scan_stop);
    benchmark::DoNotOptimize(ground);
    index = (index + 1) % pixels.size();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_LocaliseGroundFromPixel(benchmark::State& state) { localise(state, false); }
void BM_LocaliseGroundFromPixelDistorted(benchmark::State& state) { localise(state, true); }

void BM_ProjectGroundToPixel(benchmark::State& state) {
  const GeometryModel model(bench_config(true));
  const JointAngles scan_stop{48.0, 55.0};
  const Eigen::Vector2d fire{25.0, 25.0};
  for (auto _ : state) {
    auto pixel = model.localiser.pixel_from_ground(fire, scan_stop);
    benchmark::DoNotOptimize(pixel);
  }
}

void BM_AimSolve(benchmark::State& state) {
  const GeometryModel model(bench_config(false));
  const std::vector<Eigen::Vector2d> targets{{15, 15}, {25, 25}, {35, 35}, {45, 45}, {-20, 31}};
  std::size_t index = 0;
  for (auto _ : state) {
    auto solution = model.aim_solver.aim(targets[index]);
    benchmark::DoNotOptimize(solution);
    index = (index + 1) % targets.size();
  }
}

void BM_JetLanding(benchmark::State& state) {
  const GeometryModel model(bench_config(false));
  const JointAngles command{45.0, 80.0};
  for (auto _ : state) {
    auto landing = model.jet.landing(command);
    benchmark::DoNotOptimize(landing);
  }
}

// Baseline: the bare arithmetic of one ray-ground intersection (a rotation
// times a vector, a division), against which the localiser's overhead is
// read as a ratio.
void BM_BaselineRayPlaneIntersection(benchmark::State& state) {
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      Eigen::AngleAxisd(2.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d centre{0.3, 0.3, 24.6};
  const std::vector<Eigen::Vector2d> pixels = sample_pixels();
  std::size_t index = 0;
  for (auto _ : state) {
    const Eigen::Vector3d ray =
        rotation * Eigen::Vector3d{(pixels[index].x() - 639.5) / 1111.1,
                                   (pixels[index].y() - 359.5) / 1111.1, 1.0};
    Eigen::Vector3d ground = centre - (centre.z() / ray.z()) * ray;
    benchmark::DoNotOptimize(ground);
    index = (index + 1) % pixels.size();
  }
}

}  // namespace

BENCHMARK(BM_BaselineRayPlaneIntersection);
BENCHMARK(BM_LocaliseGroundFromPixel);
BENCHMARK(BM_LocaliseGroundFromPixelDistorted);
BENCHMARK(BM_ProjectGroundToPixel);
BENCHMARK(BM_AimSolve);
BENCHMARK(BM_JetLanding);
