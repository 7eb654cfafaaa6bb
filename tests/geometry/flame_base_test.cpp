// The centre of a burning pan from its image: the flame's bottom-centre
// pixel is the pan's near rim, half the pan behind which lies its centre.

#include "firetrack/geometry/flame_base.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <vector>

#include "firetrack/geometry/localisation.hpp"
#include "test_camera.hpp"

namespace firetrack::geometry {
namespace {

struct PanImage {
  Eigen::Vector2d bottom_px;
  double width_px = 0.0;
};

// What the camera sees of a round pan lying on the ground: the lowest
// point of its outline (the base the flame detector reports) and its width.
PanImage image_of_pan(const GroundLocaliser& localiser, const Eigen::Vector2d& centre_m,
                      double diameter_m, const JointAngles& joints) {
  double min_u = 1e9, max_u = -1e9, max_v = -1e9;
  for (int k = 0; k < 360; ++k) {
    const double angle = k * M_PI / 180.0;
    const Eigen::Vector2d rim =
        centre_m + 0.5 * diameter_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    const auto pixel = localiser.pixel_from_ground(rim, joints);
    EXPECT_TRUE(pixel.has_value());
    if (!pixel) continue;
    min_u = std::min(min_u, pixel->x());
    max_u = std::max(max_u, pixel->x());
    max_v = std::max(max_v, pixel->y());
  }
  return {{0.5 * (min_u + max_u), max_v}, max_u - min_u};
}

class FlameBase : public ::testing::TestWithParam<Eigen::Vector2d> {};

TEST_P(FlameBase, TheCentreLiesHalfThePanBehindItsNearRim) {
  RobotGeometry robot;
  robot.height_m = 25.0;
  robot.link_m = 0.6;
  const GroundLocaliser localiser{RobotKinematics(robot), CameraModel(test::test_intrinsics())};
  const Eigen::Vector2d fire_m = GetParam();
  // Looking at the fire along the camera's axis, as locate does.
  const JointAngles joints{std::atan2(fire_m.y(), fire_m.x()) * 180.0 / M_PI,
                           std::atan2(fire_m.norm(), robot.height_m) * 180.0 / M_PI};
  constexpr double kDiameterM = 0.5;
  const PanImage pan = image_of_pan(localiser, fire_m, kDiameterM, joints);

  const auto estimate = locate_flame_base(localiser, pan.bottom_px, pan.width_px, joints);
  ASSERT_TRUE(estimate.has_value());
  // The bottom pixel alone is the near rim: short by the pan's radius.
  EXPECT_NEAR((estimate->near_rim_m - fire_m).norm(), 0.5 * kDiameterM, 0.03);
  EXPECT_LT(estimate->near_rim_m.norm(), fire_m.norm());
  EXPECT_NEAR(estimate->width_m, kDiameterM, 0.02);
  EXPECT_LT((estimate->centre_m - fire_m).norm(), 0.03);
}

// The pan's outline row by row from its lowest pixel row up, each row's
// edges where the rim crosses it; above the pan's centre row, rows of a
// flame leaning across the view, wider than the pan and shifted downwind.
struct PanOutline {
  Eigen::Vector2d lowest_px;
  std::vector<FlameBaseRow> rows;
};

PanOutline outline_of_pan_under_a_leaning_flame(const GroundLocaliser& localiser,
                                                const Eigen::Vector2d& centre_m, double diameter_m,
                                                const JointAngles& joints) {
  std::vector<Eigen::Vector2d> rim_px;
  for (int k = 0; k < 720; ++k) {
    const double angle = k * M_PI / 360.0;
    const auto pixel = localiser.pixel_from_ground(
        centre_m + 0.5 * diameter_m * Eigen::Vector2d(std::cos(angle), std::sin(angle)), joints);
    EXPECT_TRUE(pixel.has_value());
    if (pixel) rim_px.push_back(*pixel);
  }
  double top_v = 1e9, lowest_v = -1e9, lowest_u = 0.0;
  for (const Eigen::Vector2d& p : rim_px) {
    top_v = std::min(top_v, p.y());
    if (p.y() > lowest_v) {
      lowest_v = p.y();
      lowest_u = p.x();
    }
  }
  PanOutline outline{{lowest_u, lowest_v}, {}};
  const double middle_v = 0.5 * (top_v + lowest_v);
  double widest_px = 0.0;
  for (double v = std::floor(lowest_v); v > middle_v; v -= 1.0) {
    double left = 1e9, right = -1e9;
    for (std::size_t k = 0; k < rim_px.size(); ++k) {
      const Eigen::Vector2d& a = rim_px[k];
      const Eigen::Vector2d& b = rim_px[(k + 1) % rim_px.size()];
      if ((a.y() - v) * (b.y() - v) > 0.0 || a.y() == b.y()) continue;
      const double u = a.x() + (v - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
      left = std::min(left, u);
      right = std::max(right, u);
    }
    if (left > right) continue;
    outline.rows.push_back({{left, v}, {right, v}});
    widest_px = std::max(widest_px, right - left);
  }
  // The flame above the middle: half as wide again as the pan, leaning right.
  for (int k = 0; k < 12; ++k) {
    const double v = std::floor(middle_v) - 1.0 - k;
    const double middle_u = lowest_u + 0.4 * widest_px * (k + 1);
    outline.rows.push_back({{middle_u - 0.75 * widest_px, v}, {middle_u + 0.75 * widest_px, v}});
  }
  return outline;
}

// Near, the pan's outline is many rows deep: its bottom row's chord is
// far narrower than the pan, and the flame's rows are wider. The widest
// chord of the outline's near half is the pan's.
TEST_P(FlameBase, TheWidthIsTheWidestChordOfTheOutlinesNearHalf) {
  RobotGeometry robot;
  robot.height_m = 25.0;
  robot.link_m = 0.6;
  const GroundLocaliser localiser{RobotKinematics(robot), CameraModel(test::test_intrinsics())};
  const Eigen::Vector2d fire_m = GetParam();
  const JointAngles joints{std::atan2(fire_m.y(), fire_m.x()) * 180.0 / M_PI,
                           std::atan2(fire_m.norm(), robot.height_m) * 180.0 / M_PI};
  constexpr double kDiameterM = 2.4;
  const PanOutline pan =
      outline_of_pan_under_a_leaning_flame(localiser, fire_m, kDiameterM, joints);
  ASSERT_GE(pan.rows.size(), 14u);

  const auto estimate = locate_flame_base(localiser, pan.lowest_px, pan.rows, 1, joints);
  ASSERT_TRUE(estimate.has_value());
  EXPECT_NEAR(estimate->width_m, kDiameterM, 0.05);
  EXPECT_LT((estimate->centre_m - fire_m).norm(), 0.05);
  // The bottom row alone, as a base band of one row, is short of it.
  const auto bottom_only =
      locate_flame_base(localiser, pan.lowest_px, std::span(pan.rows.data(), 1), 1, joints);
  ASSERT_TRUE(bottom_only.has_value());
  EXPECT_LT(bottom_only->width_m, 0.8 * kDiameterM);
}

INSTANTIATE_TEST_SUITE_P(PaperLayout, FlameBase,
                         ::testing::Values(Eigen::Vector2d(15.0, 15.0), Eigen::Vector2d(35.0, 35.0),
                                           Eigen::Vector2d(45.0, 45.0),
                                           Eigen::Vector2d(-20.0, 5.0)));

TEST(FlameBaseFailure, APixelAboveTheHorizonIsAnError) {
  RobotGeometry robot;
  robot.height_m = 25.0;
  const GroundLocaliser localiser{RobotKinematics(robot), CameraModel(test::test_intrinsics())};
  // Looking straight out at the horizon: the top row sees the sky.
  const auto estimate = locate_flame_base(localiser, {639.5, 0.0}, 10.0, {0.0, 90.0});
  ASSERT_FALSE(estimate.has_value());
  EXPECT_EQ(estimate.error(), LocaliseFailure::at_or_above_horizon);
}

}  // namespace
}  // namespace firetrack::geometry
