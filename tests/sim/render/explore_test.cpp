#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "firetrack/geometry/ballistics.hpp"
#include "firetrack/sim/scene_renderer.hpp"
#include "render_fixture.hpp"

using namespace firetrack;

TEST(Explore, Dump) {
  cv::setNumThreads(1);
  const cv::Size size(640, 360);
  geometry::CameraMount mount;
  mount.offset_m = {0.0, -0.25, 0.0};
  mount.pitch_deg = -4.0;
  const auto truth = sim::test::make_truth(size, mount);
  sim::RenderSettings settings;
  std::vector<sim::ScenarioDistractor> distractors = {
      {sim::DistractorKind::sun_glare, 20.0, 27.0, 2.0},
      {sim::DistractorKind::white_shirt, 28.0, 22.0, 1.8},
      {sim::DistractorKind::car, 30.0, 30.0, 4.5},
      {sim::DistractorKind::puddle, 22.0, 20.0, 2.5},
      {sim::DistractorKind::hot_object, 27.0, 26.0, 0.8}};
  sim::SceneRenderer renderer(settings, distractors);
  const auto joints = sim::test::look_at({25.0, 25.0});
  std::vector<sim::RenderedFire> fires = {{{25.0, 25.0}, 0.5, 1.0, 1.0, 0}};
  geometry::JetParameters params;
  params.pressure_mpa = 0.8;
  params.drag_per_m = 0.012;
  geometry::JetBallistics ballistics(truth.kinematics(), params);
  sim::RenderedJet jet;
  jet.present = true;
  const auto landing = ballistics.trajectory(joints, 0.02, jet.trajectory_m);
  ASSERT_TRUE(landing.has_value());
  jet.landing_m = landing->ground_m;
  std::cout << "landing " << jet.landing_m.transpose() << " points " << jet.trajectory_m.size()
            << "\n";
  for (std::size_t i = 0; i < jet.trajectory_m.size(); i += 5) {
    const auto p = truth.project(jet.trajectory_m[i], joints);
    if (p) std::cout << i << " " << p->pixel_px.transpose() << " " << p->visible << "\n";
  }
  cv::Mat vis, ir;
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 400; ++i) renderer.render_visible({&truth, joints}, fires, jet, i, vis);
  auto t1 = std::chrono::steady_clock::now();
  for (int i = 0; i < 400; ++i) renderer.render_ir({&truth, joints}, fires, i, ir);
  auto t2 = std::chrono::steady_clock::now();
  std::cout << "vis ms " << std::chrono::duration<double, std::milli>(t1 - t0).count() / 400
            << " ir ms " << std::chrono::duration<double, std::milli>(t2 - t1).count() / 400
            << "\n";
  cv::imwrite("/tmp/vis.png", vis);
  cv::imwrite("/tmp/ir.png", ir);
  auto far = joints;
  far.theta2_deg = 80;
  renderer.render_visible({&truth, far}, fires, {}, 0, vis);
  cv::imwrite("/tmp/vis_far.png", vis);
  renderer.render_ir({&truth, far}, fires, 0, ir);
  cv::imwrite("/tmp/ir_far.png", ir);
  cv::Mat fm;
  renderer.render_filter_moving({&truth, joints}, fires, jet, 0, 0.5, fm);
  cv::imwrite("/tmp/fm.png", fm);
}
