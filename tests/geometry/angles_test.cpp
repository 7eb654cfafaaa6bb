// Angle helpers: degrees at the interfaces, radians inside.

#include "firetrack/geometry/angles.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace firetrack::geometry {
namespace {

TEST(Angles, DegreesAndRadians) {
  EXPECT_DOUBLE_EQ(radians_from_degrees(180.0), std::numbers::pi);
  EXPECT_DOUBLE_EQ(radians_from_degrees(-90.0), -std::numbers::pi / 2.0);
  EXPECT_DOUBLE_EQ(degrees_from_radians(std::numbers::pi / 4.0), 45.0);
  EXPECT_DOUBLE_EQ(degrees_from_radians(radians_from_degrees(68.55)), 68.55);
}

// Into (-180, 180]: +-180 and every odd multiple of 180 land on +180.
TEST(Angles, WrapIntoHalfOpenInterval) {
  EXPECT_EQ(wrap_degrees(0.0), 0.0);
  EXPECT_EQ(wrap_degrees(180.0), 180.0);
  EXPECT_EQ(wrap_degrees(-180.0), 180.0);
  EXPECT_EQ(wrap_degrees(540.0), 180.0);
  EXPECT_EQ(wrap_degrees(-540.0), 180.0);
  EXPECT_EQ(wrap_degrees(360.0), 0.0);
  EXPECT_EQ(wrap_degrees(190.0), -170.0);
  EXPECT_EQ(wrap_degrees(-190.0), 170.0);
  EXPECT_EQ(wrap_degrees(725.0), 5.0);
  EXPECT_EQ(wrap_degrees(-179.5), -179.5);
  EXPECT_NEAR(wrap_degrees(350.0 + 1e-9), -10.0 + 1e-9, 1e-12);
}

}  // namespace
}  // namespace firetrack::geometry
