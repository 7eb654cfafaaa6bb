// correction_from_ground_error: the closed loop's step from a ground error
// to joint corrections.

#include "firetrack/geometry/aim_correction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>

namespace firetrack::geometry {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

Eigen::Vector2d at(double range_m, double bearing_deg) {
  return range_m * Eigen::Vector2d{std::cos(bearing_deg * kDeg), std::sin(bearing_deg * kDeg)};
}

TEST(AimCorrection, AzimuthIsTheBearingDifference) {
  struct Case {
    double fire_bearing;
    double landing_bearing;
    double expected;  // fire minus landing, the short way round
  };
  const Case cases[] = {
      {30.0, 20.0, 10.0},    {20.0, 30.0, -10.0},    {100.0, 80.0, 20.0},
      {-100.0, -95.0, -5.0}, {175.0, -175.0, -10.0},  // across +-180
      {-175.0, 175.0, 10.0}, {-178.0, 179.0, 3.0},   {5.0, -5.0, 10.0},
      {90.0, -60.0, 150.0},  {-60.0, 90.0, -150.0},
  };
  for (const Case& c : cases) {
    const auto correction =
        correction_from_ground_error(at(40.0, c.fire_bearing), at(40.0, c.landing_bearing), 1.0);
    ASSERT_TRUE(correction.has_value());
    EXPECT_NEAR(correction->delta_theta1_deg, c.expected, 1e-9)
        << c.fire_bearing << " " << c.landing_bearing;
    EXPECT_NEAR(correction->delta_theta2_deg, 0.0, 1e-9);  // equal ranges
  }
}

// Exact, not linearised: a 60 degree miss is corrected by 60 degrees, not
// by the lateral distance over the range.
TEST(AimCorrection, AzimuthIsExactForLargeErrors) {
  const auto correction = correction_from_ground_error(at(30.0, 75.0), at(30.0, 15.0), 1.0);
  ASSERT_TRUE(correction.has_value());
  EXPECT_NEAR(correction->delta_theta1_deg, 60.0, 1e-9);
}

TEST(AimCorrection, ElevationIsRadialErrorOverSlope) {
  // 3 m short with 0.8 m per degree: 3.75 degrees up.
  const auto short_shot = correction_from_ground_error(at(40.0, 45.0), at(37.0, 45.0), 0.8);
  ASSERT_TRUE(short_shot.has_value());
  EXPECT_NEAR(short_shot->delta_theta2_deg, 3.75, 1e-12);
  EXPECT_NEAR(short_shot->delta_theta1_deg, 0.0, 1e-9);
  // 2 m long with 2.5 m per degree, off to the side: -0.8 degrees; the
  // radial error uses ranges from the axis, not the straight-line distance.
  const auto long_shot = correction_from_ground_error(at(30.0, -120.0), at(32.0, -110.0), 2.5);
  ASSERT_TRUE(long_shot.has_value());
  EXPECT_NEAR(long_shot->delta_theta2_deg, -0.8, 1e-12);
  EXPECT_NEAR(long_shot->delta_theta1_deg, -10.0, 1e-9);
}

TEST(AimCorrection, NoAzimuthCorrectionNearTheAxis) {
  // The landing within the default 0.5 m: bearing meaningless.
  const auto near_landing = correction_from_ground_error(at(20.0, 90.0), at(0.3, -90.0), 1.0);
  ASSERT_TRUE(near_landing.has_value());
  EXPECT_EQ(near_landing->delta_theta1_deg, 0.0);
  EXPECT_NEAR(near_landing->delta_theta2_deg, 19.7, 1e-12);
  // The fire there instead.
  const auto near_fire = correction_from_ground_error(at(0.2, 10.0), at(5.0, 170.0), 2.0);
  ASSERT_TRUE(near_fire.has_value());
  EXPECT_EQ(near_fire->delta_theta1_deg, 0.0);
  EXPECT_NEAR(near_fire->delta_theta2_deg, -2.4, 1e-12);
  // Both exactly on the axis.
  const auto origin = correction_from_ground_error({0.0, 0.0}, {0.0, 0.0}, 1.0);
  ASSERT_TRUE(origin.has_value());
  EXPECT_EQ(origin->delta_theta1_deg, 0.0);
  EXPECT_EQ(origin->delta_theta2_deg, 0.0);
  // A custom radius: 3 m is inside 4 m but outside the default.
  const auto custom = correction_from_ground_error(at(3.0, 50.0), at(3.0, 40.0), 1.0, 4.0);
  ASSERT_TRUE(custom.has_value());
  EXPECT_EQ(custom->delta_theta1_deg, 0.0);
  const auto default_radius = correction_from_ground_error(at(3.0, 50.0), at(3.0, 40.0), 1.0);
  ASSERT_TRUE(default_radius.has_value());
  EXPECT_NEAR(default_radius->delta_theta1_deg, 10.0, 1e-9);
}

TEST(AimCorrection, RefusesNonPositiveSlope) {
  for (const double slope : {0.0, -0.5, -1e-12}) {
    const auto correction = correction_from_ground_error(at(40.0, 0.0), at(38.0, 0.0), slope);
    ASSERT_FALSE(correction.has_value()) << slope;
    EXPECT_EQ(correction.error(), CorrectionFailure::slope_not_positive);
  }
}

TEST(AimCorrection, RefusesNonFiniteInput) {
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d good = at(30.0, 10.0);
  for (const auto& [fire, landing, slope] :
       {std::tuple{Eigen::Vector2d{kNan, 1.0}, good, 1.0},
        std::tuple{good, Eigen::Vector2d{1.0, kNan}, 1.0}, std::tuple{good, good, kNan},
        std::tuple{good, good, inf}, std::tuple{Eigen::Vector2d{inf, 0.0}, good, 1.0}}) {
    const auto correction = correction_from_ground_error(fire, landing, slope);
    ASSERT_FALSE(correction.has_value());
    EXPECT_EQ(correction.error(), CorrectionFailure::input_not_finite);
  }
  EXPECT_NE(describe(CorrectionFailure::input_not_finite), "unknown correction failure");
  EXPECT_NE(describe(CorrectionFailure::slope_not_positive), "unknown correction failure");
}

}  // namespace
}  // namespace firetrack::geometry
