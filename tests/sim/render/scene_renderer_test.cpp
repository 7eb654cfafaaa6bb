// The renderer through the detectors: they must find what the world's truth
// puts there, for the reasons the real camera gives them (a flame's flicker,
// the jet's brightness and colour, a ground that moves with the view).

#include "firetrack/sim/scene_renderer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <vector>

#include "firetrack/geometry/ballistics.hpp"
#include "firetrack/vision/flame_detector.hpp"
#include "firetrack/vision/flame_tracker.hpp"
#include "firetrack/vision/landing_detector.hpp"
#include "render_fixture.hpp"

namespace firetrack::sim {
namespace {

using test::camera_of;
using test::look_at;
using test::make_truth;

const cv::Size kSize(640, 360);
const Eigen::Vector2d kFire(25.0, 25.0);

RenderedFire pan_fire(const Eigen::Vector2d& at, std::uint32_t index = 0) {
  RenderedFire fire;
  fire.ground_m = at;
  fire.diameter_m = 0.5;
  fire.flame_height_m = 1.0;
  fire.intensity = 1.0;
  fire.index = index;
  return fire;
}

// Daylight distractors that must not look like a flame through the filter.
std::vector<ScenarioDistractor> daylight_distractors() {
  return {{DistractorKind::sun_glare, 21.0, 27.0, 2.0},
          {DistractorKind::white_shirt, 28.0, 22.5, 1.8},
          {DistractorKind::car, 30.0, 29.0, 4.5},
          {DistractorKind::puddle, 22.0, 21.0, 2.5}};
}

Eigen::Vector2d projected(const geometry::GroundLocaliser& truth, const Eigen::Vector3d& point_m,
                          const geometry::JointAngles& joints) {
  const std::optional<geometry::Projection> p = truth.project(point_m, joints);
  EXPECT_TRUE(p.has_value() && p->visible);
  return p ? p->pixel_px : Eigen::Vector2d::Zero();
}

// The pan's near edge: its point nearest the camera, horizontally.
Eigen::Vector3d near_edge(const geometry::GroundLocaliser& truth,
                          const geometry::JointAngles& joints, const RenderedFire& fire) {
  const Eigen::Vector2d camera =
      truth.kinematics().ground_from_camera(joints).translation().head<2>();
  const Eigen::Vector2d toward = (camera - fire.ground_m).normalized();
  const Eigen::Vector2d edge = fire.ground_m + 0.5 * fire.diameter_m * toward;
  return {edge.x(), edge.y(), 0.0};
}

const vision::FlameCandidate* nearest(const vision::FlameDetection& detection,
                                      const Eigen::Vector2d& px) {
  const vision::FlameCandidate* best = nullptr;
  double best_distance = 1e9;
  for (const auto& c : detection.candidates) {
    const double d = std::hypot(c.bottom_px.x - px.x(), c.bottom_px.y - px.y());
    if (d < best_distance) {
      best_distance = d;
      best = &c;
    }
  }
  return best_distance < 20.0 ? best : nullptr;
}

struct FlameCase {
  const char* name;
  geometry::Distortion distortion;
  double theta1_offset_deg;  // looks to one side, so that the fire lies off centre
  double theta2_offset_deg;
};

class FlameBase : public ::testing::TestWithParam<FlameCase> {};

// (1) The flame detector finds the fire, and its base point is the
// projection of the pan's near edge: the lowest point of a burning disc seen
// from above. The centre of the pan lies a couple of pixels higher.
TEST_P(FlameBase, DetectorFindsTheFireAtItsProjectedBase) {
  const FlameCase& c = GetParam();
  const auto truth = make_truth(kSize, {}, c.distortion);
  const TrueCamera camera = camera_of(truth);
  geometry::JointAngles joints = look_at(kFire);
  joints.theta1_deg += c.theta1_offset_deg;
  joints.theta2_deg += c.theta2_offset_deg;
  RenderSettings settings;
  SceneRenderer renderer(settings, daylight_distractors());
  const RenderedFire fire = pan_fire(kFire);
  const Eigen::Vector2d base_px = projected(truth, near_edge(truth, joints, fire), joints);
  const Eigen::Vector2d centre_px = projected(truth, {kFire.x(), kFire.y(), 0.0}, joints);
  vision::FlameDetector detector;
  vision::FlameDetection detection;
  cv::Mat frame;
  double worst_px = 0.0;
  for (std::uint64_t frame_index = 0; frame_index < 7; ++frame_index) {
    renderer.render_ir({&camera, joints}, {fire}, frame_index, frame);
    detector.detect(frame, detection);
    ASSERT_EQ(detection.verdict, vision::FrameVerdict::usable);
    // The daylight distractors are faint through the filter: the fire only.
    ASSERT_EQ(detection.candidates.size(), 1U) << "frame " << frame_index;
    const vision::FlameCandidate* flame = nearest(detection, base_px);
    ASSERT_NE(flame, nullptr) << "frame " << frame_index;
    const double error_px =
        std::hypot(flame->bottom_px.x - base_px.x(), flame->bottom_px.y - base_px.y());
    worst_px = std::max(worst_px, error_px);
    // The optics' spread (sigma 0.7 px) and the rim's partial pixels put the
    // last row at half the peak up to a row and a half above the rim.
    EXPECT_LE(error_px, 2.0) << "frame " << frame_index << ": detected (" << flame->bottom_px.x
                             << ", " << flame->bottom_px.y << "), near edge (" << base_px.x()
                             << ", " << base_px.y() << ")";
  }
  std::printf("[ %s ] base error at most %.2f px; the pan's centre is %.2f px from its near edge\n",
              c.name, worst_px, (centre_px - base_px).norm());
}

INSTANTIATE_TEST_SUITE_P(
    Lenses, FlameBase,
    ::testing::Values(FlameCase{"pinhole_centre", {}, 0.0, 0.0},
                      FlameCase{"pinhole_corner", {}, 20.0, 9.0},
                      FlameCase{"barrel_corner", {-0.12, 0.03, 0.0, 0.0, 0.0}, 20.0, 9.0}),
    [](const ::testing::TestParamInfo<FlameCase>& info) { return std::string(info.param.name); });

double coefficient_of_variation(const std::vector<double>& values) {
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  double variance = 0.0;
  for (double v : values) variance += (v - mean) * (v - mean);
  variance /= static_cast<double>(values.size());
  return std::sqrt(variance) / mean;
}

// (2) A hot object is as bright as a flame through the filter, so the
// detector reports it, but it is steady: over the tracker's window its area
// and brightness vary far less than a flame's, below the tracker's flicker
// cue, which the flame reaches.
TEST(SceneRenderer, HotObjectIsSteadyWhereAFlameFlickers) {
  const auto truth = make_truth(kSize);
  const TrueCamera camera = camera_of(truth);
  const geometry::JointAngles joints = look_at(kFire);
  const Eigen::Vector2d hot_at(27.5, 23.0);
  SceneRenderer renderer({}, {{DistractorKind::hot_object, hot_at.x(), hot_at.y(), 0.8}});
  const RenderedFire fire = pan_fire(kFire);
  const Eigen::Vector2d fire_px = projected(truth, near_edge(truth, joints, fire), joints);
  const Eigen::Vector2d hot_px = projected(truth, {hot_at.x(), hot_at.y(), 0.24}, joints);
  const vision::FlameTrackerParams tracker;
  vision::FlameDetector detector;
  vision::FlameDetection detection;
  cv::Mat frame;
  for (std::uint64_t first = 0; first < 21; first += 7) {
    std::vector<double> flame_area, flame_mean, hot_area, hot_mean;
    for (std::uint64_t frame_index = first; frame_index < first + 7; ++frame_index) {
      renderer.render_ir({&camera, joints}, {fire}, frame_index, frame);
      detector.detect(frame, detection);
      const vision::FlameCandidate* flame = nearest(detection, fire_px);
      ASSERT_NE(flame, nullptr) << "frame " << frame_index;
      const vision::FlameCandidate* hot = nullptr;
      for (const auto& c : detection.candidates) {
        if (std::hypot(c.centroid_px.x - hot_px.x(), c.centroid_px.y - hot_px.y()) < 10.0) {
          hot = &c;
        }
      }
      ASSERT_NE(hot, nullptr) << "frame " << frame_index;
      flame_area.push_back(flame->area_px);
      flame_mean.push_back(flame->mean_intensity);
      hot_area.push_back(hot->area_px);
      hot_mean.push_back(hot->mean_intensity);
    }
    const double flame_area_cv = coefficient_of_variation(flame_area);
    const double hot_area_cv = coefficient_of_variation(hot_area);
    const double flame_mean_cv = coefficient_of_variation(flame_mean);
    const double hot_mean_cv = coefficient_of_variation(hot_mean);
    std::printf(
        "frames %d-%d: area variation flame %.4f, hot object %.4f; brightness flame %.4f, "
        "hot object %.4f\n",
        static_cast<int>(first), static_cast<int>(first + 6), flame_area_cv, hot_area_cv,
        flame_mean_cv, hot_mean_cv);
    EXPECT_LT(hot_area_cv, 0.4 * flame_area_cv);
    EXPECT_LT(hot_mean_cv, 0.4 * flame_mean_cv);
    EXPECT_GE(std::max(flame_area_cv, flame_mean_cv), tracker.min_flicker);
    EXPECT_LT(std::max(hot_area_cv, hot_mean_cv), tracker.min_flicker);
  }
}

// The camera as config/sim.toml mounts it: 0.3 m below the outlet, looking
// 6 degrees lower than the nozzle. From below the jet the image of its path
// runs monotonically from the top edge down to the landing point. (From
// above it would fold back: the near stream rises in the image toward the
// nozzle axis's vanishing point while the far part, drooping under gravity,
// comes back down over it, and the landing point would lie on the near
// stream.)
geometry::CameraMount jet_camera_mount() {
  geometry::CameraMount mount;
  mount.offset_m = {0.0, 0.3, 0.0};
  mount.pitch_deg = -6.0;
  return mount;
}

struct JetScene {
  RenderedJet jet;
  cv::Point2d nozzle_px;
  Eigen::Vector2d landing_px;
};

JetScene make_jet(const geometry::GroundLocaliser& truth, const geometry::JointAngles& joints) {
  geometry::JetParameters parameters;
  parameters.pressure_mpa = 0.8;
  parameters.drag_per_m = 0.012;
  const geometry::JetBallistics ballistics(truth.kinematics(), parameters);
  JetScene scene;
  scene.jet.present = true;
  const auto landing = ballistics.trajectory(joints, 0.02, scene.jet.trajectory_m);
  EXPECT_TRUE(landing.has_value());
  scene.jet.landing_m = landing->ground_m;
  for (const Eigen::Vector3d& p : scene.jet.trajectory_m) {
    const auto projection = truth.project(p, joints);
    if (projection && projection->visible) {
      scene.nozzle_px = {projection->pixel_px.x(), projection->pixel_px.y()};
      break;
    }
  }
  scene.landing_px =
      projected(truth, {scene.jet.landing_m.x(), scene.jet.landing_m.y(), 0.0}, joints);
  return scene;
}

// (3) The landing detector follows the rendered jet from where it enters
// the image to its splash, within 2% of the image height of the truth.
TEST(SceneRenderer, LandingDetectorFindsTheProjectedLandingPoint) {
  const auto truth = make_truth(kSize, jet_camera_mount());
  const TrueCamera camera = camera_of(truth);
  for (const double theta2_extra_deg : {0.0, 3.0, 6.0}) {
    geometry::JointAngles joints = look_at(kFire);
    joints.theta2_deg += theta2_extra_deg;  // as the elevation compensation would
    const JetScene scene = make_jet(truth, joints);
    SceneRenderer renderer({}, {{DistractorKind::sun_glare, 14.0, 22.0, 2.0}});
    vision::LandingPointDetector detector;
    vision::JetDetection detection;
    cv::Mat frame;
    for (std::uint64_t frame_index = 0; frame_index < 5; ++frame_index) {
      renderer.render_visible({&camera, joints}, {pan_fire(kFire)}, scene.jet, frame_index, frame);
      detector.detect(frame, scene.nozzle_px, detection);
      ASSERT_TRUE(detection.found) << "theta2 +" << theta2_extra_deg << ", frame " << frame_index;
      const double error_px = std::hypot(detection.landing_px.x - scene.landing_px.x(),
                                         detection.landing_px.y - scene.landing_px.y());
      EXPECT_LE(error_px, 0.02 * kSize.height)
          << "theta2 +" << theta2_extra_deg << ", frame " << frame_index << ": detected ("
          << detection.landing_px.x << ", " << detection.landing_px.y << "), truth ("
          << scene.landing_px.x() << ", " << scene.landing_px.y() << "), nozzle ("
          << scene.nozzle_px.x << ", " << scene.nozzle_px.y << ")";
    }
  }
}

// (4) Determinism: the same inputs give the same bytes, from the same
// renderer or a fresh one; another frame index gives other noise.
TEST(SceneRenderer, IsDeterministicAndTheNoiseChangesPerFrame) {
  const auto truth = make_truth(kSize, jet_camera_mount());
  const TrueCamera camera = camera_of(truth);
  const geometry::JointAngles joints = look_at(kFire);
  const JetScene scene = make_jet(truth, joints);
  const std::vector<RenderedFire> fires = {pan_fire(kFire)};
  SceneRenderer first({}, daylight_distractors());
  SceneRenderer second({}, daylight_distractors());
  cv::Mat a, b, c, d;
  first.render_visible({&camera, joints}, fires, scene.jet, 5, a);
  first.render_visible({&camera, joints}, fires, scene.jet, 5, b);
  second.render_visible({&camera, joints}, fires, scene.jet, 5, c);
  first.render_visible({&camera, joints}, fires, scene.jet, 6, d);
  ASSERT_EQ(a.type(), CV_8UC3);
  ASSERT_EQ(a.size(), kSize);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a, c, cv::NORM_INF), 0.0);
  const cv::Mat differs = a.reshape(1) != d.reshape(1);
  const double changed = cv::countNonZero(differs) / (a.total() * 3.0);
  EXPECT_GT(changed, 0.5);

  first.render_ir({&camera, joints}, fires, 5, a);
  second.render_ir({&camera, joints}, fires, 5, c);
  first.render_ir({&camera, joints}, fires, 6, d);
  ASSERT_EQ(a.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(a, c, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::countNonZero(a != d) / static_cast<double>(a.total()), 0.5);
}

cv::Mat grey_patch(const cv::Mat& frame, const cv::Rect& patch) {
  cv::Mat grey;
  cv::cvtColor(frame(patch), grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(grey, CV_64F);
  return grey;
}

// (5) The ground texture is fixed on the ground: after a small pan or tilt
// a patch of it moves by the amount the true camera projects.
TEST(SceneRenderer, GroundTextureMovesWithTheView) {
  const auto truth = make_truth(kSize);
  const TrueCamera camera = camera_of(truth);
  RenderSettings settings;
  settings.noise_sigma = 0.0;
  SceneRenderer renderer(settings, {});
  const geometry::JointAngles before = look_at(kFire);
  const cv::Rect patch(kSize.width / 2 - 64, kSize.height / 2 - 64, 128, 128);
  const Eigen::Vector2d centre(patch.x + 63.5, patch.y + 63.5);
  const auto ground = truth.ground_from_pixel(centre, before);
  ASSERT_TRUE(ground.has_value());
  cv::Mat window;
  cv::createHanningWindow(window, patch.size(), CV_64F);
  cv::Mat frame_before, frame_after;
  renderer.render_visible({&camera, before}, {}, {}, 0, frame_before);
  for (const auto& [pan_deg, tilt_deg] : {std::pair{0.4, 0.0}, std::pair{0.0, 0.3}}) {
    geometry::JointAngles after = before;
    after.theta1_deg += pan_deg;
    after.theta2_deg += tilt_deg;
    renderer.render_visible({&camera, after}, {}, {}, 1, frame_after);
    const Eigen::Vector2d expected =
        projected(truth, {ground->x(), ground->y(), 0.0}, after) - centre;
    const cv::Point2d measured =
        cv::phaseCorrelate(grey_patch(frame_before, patch), grey_patch(frame_after, patch), window);
    std::printf("pan %.1f tilt %.1f deg: expected (%.2f, %.2f) px, measured (%.2f, %.2f) px\n",
                pan_deg, tilt_deg, expected.x(), expected.y(), measured.x, measured.y);
    ASSERT_GT(expected.norm(), 2.0);
    EXPECT_NEAR(measured.x, expected.x(), 0.5);
    EXPECT_NEAR(measured.y, expected.y(), 0.5);
  }
}

// (6) In a visible frame the flame is orange, never water-coloured (blue at
// least red and bright), so the landing detector cannot take it for water.
TEST(SceneRenderer, VisibleFlameIsNotWaterColoured) {
  const auto truth = make_truth(kSize);
  const TrueCamera camera = camera_of(truth);
  const geometry::JointAngles joints = look_at(kFire);
  RenderSettings settings;
  settings.noise_sigma = 0.0;
  SceneRenderer renderer(settings, {});
  cv::Mat with_fire, without;
  for (std::uint64_t frame_index = 0; frame_index < 7; ++frame_index) {
    renderer.render_visible({&camera, joints}, {pan_fire(kFire)}, {}, frame_index, with_fire);
    renderer.render_visible({&camera, joints}, {}, {}, frame_index, without);
    int flame_pixels = 0;
    int water_coloured = 0;
    double red_minus_blue = 0.0;
    for (int y = 0; y < kSize.height; ++y) {
      for (int x = 0; x < kSize.width; ++x) {
        const cv::Vec3b p = with_fire.at<cv::Vec3b>(y, x);
        const cv::Vec3b q = without.at<cv::Vec3b>(y, x);
        if (std::max({std::abs(p[0] - q[0]), std::abs(p[1] - q[1]), std::abs(p[2] - q[2])}) < 8) {
          continue;
        }
        ++flame_pixels;
        red_minus_blue += p[2] - p[0];
        const double grey = 0.114 * p[0] + 0.587 * p[1] + 0.299 * p[2];
        if (p[0] >= p[2] && grey >= settings.visible_ground_level + 30.0) ++water_coloured;
      }
    }
    ASSERT_GT(flame_pixels, 20) << "frame " << frame_index;
    EXPECT_EQ(water_coloured, 0) << "frame " << frame_index;
    EXPECT_GT(red_minus_blue / flame_pixels, 80.0) << "frame " << frame_index;
  }
}

// Looking at the horizon: sky above, hazy ground below, nothing undefined.
TEST(SceneRenderer, SkyAboveTheHorizon) {
  const auto truth = make_truth(kSize);
  const TrueCamera camera = camera_of(truth);
  geometry::JointAngles joints = look_at(kFire);
  joints.theta2_deg = 90.0;
  SceneRenderer renderer({}, {});
  cv::Mat frame, ir;
  renderer.render_visible({&camera, joints}, {}, {}, 0, frame);
  renderer.render_ir({&camera, joints}, {}, 0, ir);
  const cv::Scalar top = cv::mean(frame.rowRange(0, 20));
  const cv::Scalar bottom = cv::mean(frame.rowRange(kSize.height - 20, kSize.height));
  EXPECT_GT(top[0], top[2]);            // blue sky
  EXPECT_GT(top[1], bottom[1] + 40.0);  // brighter than the ground
  EXPECT_LT(cv::mean(ir.rowRange(0, 20))[0],
            cv::mean(ir.rowRange(kSize.height - 20, kSize.height))[0]);
}

// A frame exposed while the filter moves is a smeared mix of both.
TEST(SceneRenderer, FilterMovingFrameIsASmearedMix) {
  const auto truth = make_truth(kSize, jet_camera_mount());
  const TrueCamera camera = camera_of(truth);
  const geometry::JointAngles joints = look_at(kFire);
  const JetScene scene = make_jet(truth, joints);
  SceneRenderer renderer({}, daylight_distractors());
  cv::Mat mixed, visible, ir;
  renderer.render_filter_moving({&camera, joints}, {pan_fire(kFire)}, scene.jet, 3, 0.5, mixed);
  renderer.render_visible({&camera, joints}, {pan_fire(kFire)}, scene.jet, 3, visible);
  renderer.render_ir({&camera, joints}, {pan_fire(kFire)}, 3, ir);
  ASSERT_EQ(mixed.type(), CV_8UC3);
  ASSERT_EQ(mixed.size(), kSize);
  const double mean_mixed = cv::mean(mixed)[1];
  EXPECT_LT(mean_mixed, cv::mean(visible)[1] - 20.0);
  EXPECT_GT(mean_mixed, cv::mean(ir)[0] + 20.0);
  // Smeared: far less fine detail than the visible frame.
  cv::Mat grey_mixed, grey_visible, dx_mixed, dx_visible;
  cv::cvtColor(mixed, grey_mixed, cv::COLOR_BGR2GRAY);
  cv::cvtColor(visible, grey_visible, cv::COLOR_BGR2GRAY);
  cv::Sobel(grey_mixed, dx_mixed, CV_32F, 1, 0);
  cv::Sobel(grey_visible, dx_visible, CV_32F, 1, 0);
  EXPECT_LT(cv::mean(cv::abs(dx_mixed))[0], 0.6 * cv::mean(cv::abs(dx_visible))[0]);
}

TEST(SceneRenderer, RejectsAViewWithoutCameraOrOfAnotherSize) {
  SceneRenderer renderer({}, {});
  cv::Mat frame;
  EXPECT_THROW(renderer.render_ir({nullptr, {}}, {}, 0, frame), std::invalid_argument);
  const auto truth = make_truth({1280, 720});
  const TrueCamera camera = camera_of(truth);
  EXPECT_THROW(renderer.render_ir({&camera, look_at(kFire)}, {}, 0, frame), std::invalid_argument);
}

}  // namespace
}  // namespace firetrack::sim
