// Eq 4 and 5 as the paper states them (paper_camera_point_from_offset)
// against the general GroundLocaliser, for a camera mounted without error.
//
// The paper's camera point (X, Y, Z) is in the camera frame: X right, Y down
// the image, Z along the optical axis, which for a mount without error is the
// nozzle frame at the outlet. By hand, for geometric angles (t1, t2):
//   x = ( sin t1, -cos t1, 0)
//   y = (-cos t1 cos t2, -sin t1 cos t2, -sin t2)
//   z = ( sin t2 cos t1,  sin t2 sin t1, -cos t2)
//   outlet = (0, 0, H) + L z, at height H' = H - L cos t2 (eq 3)
// and the ground point is outlet + X x + Y y + Z z.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "firetrack/geometry/camera_model.hpp"
#include "firetrack/geometry/kinematics.hpp"
#include "firetrack/geometry/localisation.hpp"

namespace firetrack::geometry {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kFocalM = 0.004;
constexpr double kPpi = 7055.6;
constexpr double kPixelM = 0.0254 / kPpi;
constexpr double kHeightM = 25.0;
constexpr double kLinkM = 0.6;

PaperCameraForm paper_camera() { return {kFocalM, kPpi, 1280, 720}; }

GroundLocaliser paper_localiser() {
  RobotGeometry geometry;
  geometry.height_m = kHeightM;
  geometry.link_m = kLinkM;
  return GroundLocaliser(RobotKinematics(geometry), CameraModel::from_paper_form(paper_camera()));
}

Eigen::Vector3d ground_from_paper_camera(const Eigen::Vector3d& camera_point, double t1_deg,
                                         double t2_deg) {
  const double s1 = std::sin(t1_deg * kDeg), c1 = std::cos(t1_deg * kDeg);
  const double s2 = std::sin(t2_deg * kDeg), c2 = std::cos(t2_deg * kDeg);
  const Eigen::Vector3d x_axis{s1, -c1, 0.0};
  const Eigen::Vector3d y_axis{-c1 * c2, -s1 * c2, -s2};
  const Eigen::Vector3d z_axis{s2 * c1, s2 * s1, -c2};
  const Eigen::Vector3d outlet = Eigen::Vector3d{0.0, 0.0, kHeightM} + kLinkM * z_axis;
  return outlet + camera_point.x() * x_axis + camera_point.y() * y_axis + camera_point.z() * z_axis;
}

double camera_height_m(double t2_deg) { return kHeightM - kLinkM * std::cos(t2_deg * kDeg); }

// The image centre in pixels, OpenCV style: pixel centres at integers.
constexpr double kCx = 639.5;
constexpr double kCy = 359.5;

TEST(PaperLocalisation, AgreesWithGroundLocaliserOverTheImage) {
  const GroundLocaliser localiser = paper_localiser();
  int compared = 0;
  for (const double t1 : {-135.0, -20.0, 45.0, 170.0}) {
    for (const double t2 : {30.0, 50.0, 65.0}) {
      for (double u = 0.0; u <= 1279.0; u += 159.875) {
        for (double v = 0.0; v <= 719.0; v += 89.875) {
          const double dm = (u - kCx) * kPixelM;
          const double dn = (v - kCy) * kPixelM;
          const auto paper =
              paper_camera_point_from_offset(dm, dn, kFocalM, camera_height_m(t2), t2);
          const auto general = localiser.ground_from_pixel({u, v}, {t1, t2});
          ASSERT_TRUE(paper.has_value()) << u << "," << v;
          ASSERT_TRUE(general.has_value()) << u << "," << v;
          const Eigen::Vector3d ground = ground_from_paper_camera(*paper, t1, t2);
          EXPECT_NEAR(ground.z(), 0.0, 1e-9);
          EXPECT_NEAR(ground.x(), general->x(), 1e-7) << t1 << " " << t2 << " " << u << "," << v;
          EXPECT_NEAR(ground.y(), general->y(), 1e-7) << t1 << " " << t2 << " " << u << "," << v;
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 4 * 3 * 9 * 9);
}

// Eq 5 divides by dm; on the centre column the ray lies in the vertical plane
// of the azimuth at t2 - atan(dn / f) from the vertical, so the ground point
// is L sin t2 + H' tan(t2 - atan(dn / f)) along the azimuth.
TEST(PaperLocalisation, CentreColumnIsExact) {
  const GroundLocaliser localiser = paper_localiser();
  const double t1 = 45.0;
  for (const double t2 : {40.3, 54.7, 63.2}) {
    for (const double v : {0.0, 200.0, 359.5, 500.0, 719.0}) {
      const double dn = (v - kCy) * kPixelM;
      const auto paper = paper_camera_point_from_offset(0.0, dn, kFocalM, camera_height_m(t2), t2);
      ASSERT_TRUE(paper.has_value());
      ASSERT_TRUE(paper->allFinite());
      EXPECT_EQ(paper->x(), 0.0);

      const double radius = kLinkM * std::sin(t2 * kDeg) +
                            camera_height_m(t2) * std::tan(t2 * kDeg - std::atan(dn / kFocalM));
      const Eigen::Vector2d expected =
          radius * Eigen::Vector2d{std::cos(t1 * kDeg), std::sin(t1 * kDeg)};
      const Eigen::Vector3d ground = ground_from_paper_camera(*paper, t1, t2);
      EXPECT_NEAR(ground.z(), 0.0, 1e-9);
      EXPECT_NEAR((ground.head<2>() - expected).norm(), 0.0, 1e-9) << t2 << " " << v;

      const auto general = localiser.ground_from_pixel({kCx, v}, {t1, t2});
      ASSERT_TRUE(general.has_value());
      ASSERT_TRUE(general->allFinite());
      EXPECT_NEAR((*general - expected).norm(), 0.0, 1e-9) << t2 << " " << v;
    }
  }
}

// Off the centre column the point satisfies eq 4's magnitude and eq 5's
// ratios: |X| = |dm| H' / (cos(t2 - atan(dn/f)) sqrt(f^2 + dn^2)),
// Y = X dn / dm, Z = f X / dm.
TEST(PaperLocalisation, SatisfiesEquationsFourAndFive) {
  const double t2 = 55.0;
  const double h = camera_height_m(t2);
  for (const double dm : {-2.0e-3, -1.0e-4, 3.0e-4, 2.2e-3}) {
    for (const double dn : {-1.2e-3, 0.0, 8.0e-4}) {
      const auto point = paper_camera_point_from_offset(dm, dn, kFocalM, h, t2);
      ASSERT_TRUE(point.has_value());
      const double magnitude =
          std::abs(dm) * h /
          (std::cos(t2 * kDeg - std::atan(dn / kFocalM)) * std::sqrt(kFocalM * kFocalM + dn * dn));
      EXPECT_NEAR(std::abs(point->x()), magnitude, 1e-12 * magnitude);
      // Right of the image is +X in the camera frame (OpenCV x right).
      EXPECT_EQ(std::signbit(point->x()), std::signbit(dm));
      EXPECT_NEAR(point->y(), point->x() * dn / dm, 1e-12 * (1.0 + std::abs(point->y())));
      EXPECT_NEAR(point->z(), kFocalM * point->x() / dm, 1e-12 * point->z());
    }
  }
}

}  // namespace
}  // namespace firetrack::geometry
