// The centre of a burning pan from its image: the flame's bottom-centre
// pixel is the pan's near rim, half the pan behind which lies its centre.

#include "firetrack/geometry/flame_base.hpp"

#include <gtest/gtest.h>

#include <cmath>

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
