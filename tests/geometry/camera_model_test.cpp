// CameraModel: the paper's form (eq 2), the lens model against OpenCV, and
// the sensor's boundaries.

#include "firetrack/geometry/camera_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <vector>

namespace firetrack::geometry {
namespace {

constexpr double kFocalM = 0.004;
constexpr double kPpi = 7055.6;

CameraIntrinsics distorted_intrinsics() {
  CameraIntrinsics in;
  in.fx_px = 1111.0;
  in.fy_px = 1113.0;
  in.cx_px = 641.2;
  in.cy_px = 357.9;
  in.width_px = 1280;
  in.height_px = 720;
  in.distortion = {-0.12, 0.03, 0.0005, -0.0003, 0.0};
  return in;
}

cv::Matx33d camera_matrix(const CameraIntrinsics& in) {
  return {in.fx_px, 0.0, in.cx_px, 0.0, in.fy_px, in.cy_px, 0.0, 0.0, 1.0};
}

std::vector<double> distortion_coefficients(const Distortion& d) {
  return {d.k1, d.k2, d.p1, d.p2, d.k3};
}

TEST(CameraModel, FromPaperForm) {
  const CameraModel camera = CameraModel::from_paper_form({kFocalM, kPpi, 1280, 720});
  // One pixel is 0.0254 / 7055.6 m = 3.6 um; 4 mm is 1111.1 of them.
  const double pixel_m = 0.0254 / kPpi;
  EXPECT_NEAR(pixel_size_m_from_ppi(kPpi), pixel_m, 1e-18);
  EXPECT_NEAR(pixel_m, 3.6e-6, 1e-9);
  EXPECT_NEAR(camera.intrinsics().fx_px, kFocalM / pixel_m, 1e-9);
  EXPECT_NEAR(camera.intrinsics().fx_px, 1111.118, 1e-3);
  EXPECT_EQ(camera.intrinsics().fy_px, camera.intrinsics().fx_px);
  // Pixel centres at integers: the image centre lies between 0 and w - 1.
  EXPECT_EQ(camera.intrinsics().cx_px, 639.5);
  EXPECT_EQ(camera.intrinsics().cy_px, 359.5);
  EXPECT_EQ(camera.intrinsics().width_px, 1280);
  EXPECT_EQ(camera.intrinsics().height_px, 720);
  EXPECT_TRUE(camera.intrinsics().distortion.is_zero());
}

TEST(CameraModel, PaperFormRoundTrip) {
  const CameraModel camera = CameraModel::from_paper_form({kFocalM, kPpi, 1280, 720});
  const auto paper = camera.paper_form(kPpi);
  ASSERT_TRUE(paper.has_value());
  EXPECT_NEAR(paper->focal_length_m, kFocalM, 1e-15);
  EXPECT_EQ(paper->linear_resolution_ppi, kPpi);
  EXPECT_EQ(paper->width_px, 1280);
  EXPECT_EQ(paper->height_px, 720);
  // The same camera described at twice the sensor resolution has pixels
  // half the size, so half the focal length in metres for the same fx.
  const auto finer = camera.paper_form(2.0 * kPpi);
  ASSERT_TRUE(finer.has_value());
  EXPECT_NEAR(finer->focal_length_m, 0.5 * kFocalM, 1e-15);
  EXPECT_FALSE(camera.paper_form(0.0).has_value());
  EXPECT_FALSE(camera.paper_form(-kPpi).has_value());
}

TEST(CameraModel, PaperFormCannotDescribeEveryCamera) {
  const CameraIntrinsics centred =
      CameraModel::from_paper_form({kFocalM, kPpi, 1280, 720}).intrinsics();
  ASSERT_TRUE(CameraModel(centred).paper_form(kPpi).has_value());
  for (int which = 0; which < 5; ++which) {
    CameraIntrinsics in = centred;
    Distortion& d = in.distortion;
    (which == 0 ? d.k1 : which == 1 ? d.k2 : which == 2 ? d.p1 : which == 3 ? d.p2 : d.k3) = 1e-4;
    EXPECT_FALSE(CameraModel(in).paper_form(kPpi).has_value()) << "coefficient " << which;
  }
  CameraIntrinsics off_centre = centred;
  off_centre.cx_px += 1.0;
  EXPECT_FALSE(CameraModel(off_centre).paper_form(kPpi).has_value());
  off_centre = centred;
  off_centre.cy_px -= 0.5;
  EXPECT_FALSE(CameraModel(off_centre).paper_form(kPpi).has_value());
  CameraIntrinsics unequal = centred;
  unequal.fy_px *= 1.001;
  EXPECT_FALSE(CameraModel(unequal).paper_form(kPpi).has_value());
}

TEST(CameraModel, WithoutDistortionIsAPinhole) {
  CameraIntrinsics in = distorted_intrinsics();
  in.distortion = {};
  const CameraModel camera(in);
  const Eigen::Vector2d pixel = camera.pixel_from_normalised({0.25, -0.125});
  EXPECT_NEAR(pixel.x(), 1111.0 * 0.25 + 641.2, 1e-12);
  EXPECT_NEAR(pixel.y(), 1113.0 * -0.125 + 357.9, 1e-12);
  const auto back = camera.normalised_from_pixel(pixel);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(back->x(), 0.25, 1e-15);
  EXPECT_NEAR(back->y(), -0.125, 1e-15);
}

// cv::projectPoints of (x, y, 1) with no rotation or translation is OpenCV's
// own distortion model applied to normalised coordinates.
TEST(CameraModel, DistortionMatchesOpenCvProjection) {
  const CameraIntrinsics in = distorted_intrinsics();
  const CameraModel camera(in);
  std::vector<cv::Point3d> object;
  for (double x = -0.6; x <= 0.6; x += 0.1) {
    for (double y = -0.35; y <= 0.35; y += 0.07) object.emplace_back(x, y, 1.0);
  }
  std::vector<cv::Point2d> projected;
  cv::projectPoints(object, cv::Vec3d::zeros(), cv::Vec3d::zeros(), camera_matrix(in),
                    distortion_coefficients(in.distortion), projected);
  ASSERT_EQ(projected.size(), object.size());
  for (std::size_t i = 0; i < object.size(); ++i) {
    const Eigen::Vector2d pixel = camera.pixel_from_normalised({object[i].x, object[i].y});
    EXPECT_NEAR(pixel.x(), projected[i].x, 1e-9) << i;
    EXPECT_NEAR(pixel.y(), projected[i].y, 1e-9) << i;
  }
}

TEST(CameraModel, UndistortionInvertsDistortion) {
  const CameraModel camera(distorted_intrinsics());
  int checked = 0;
  // A 21 x 21 grid from the sensor's outer corner to its opposite corner.
  for (int i = 0; i <= 20; ++i) {
    for (int j = 0; j <= 20; ++j) {
      const double u = -0.5 + 1280.0 * i / 20.0;
      const double v = -0.5 + 720.0 * j / 20.0;
      const Eigen::Vector2d pixel{u, v};
      const auto normalised = camera.normalised_from_pixel(pixel);
      ASSERT_TRUE(normalised.has_value()) << u << "," << v;
      EXPECT_NEAR((camera.pixel_from_normalised(*normalised) - pixel).norm(), 0.0, 1e-9)
          << u << "," << v;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 21 * 21);
  // And the other way round.
  for (double x = -0.55; x <= 0.55; x += 0.05) {
    for (double y = -0.3; y <= 0.3; y += 0.05) {
      const auto back = camera.normalised_from_pixel(camera.pixel_from_normalised({x, y}));
      ASSERT_TRUE(back.has_value());
      EXPECT_NEAR(back->x(), x, 1e-12);
      EXPECT_NEAR(back->y(), y, 1e-12);
    }
  }
}

// OpenCV's undistortPoints iterates a fixed point; run it to convergence
// (1000 iterations or a reprojection error below 1e-12 px) and compare in
// pixels (normalised difference times the focal length).
TEST(CameraModel, UndistortionAgreesWithOpenCv) {
  const CameraIntrinsics in = distorted_intrinsics();
  const CameraModel camera(in);
  std::vector<cv::Point2d> pixels;
  for (double u = 0.0; u <= 1279.0; u += 79.9375) {
    for (double v = 0.0; v <= 719.0; v += 44.9375) pixels.emplace_back(u, v);
  }
  std::vector<cv::Point2d> undistorted;
  cv::undistortPoints(
      pixels, undistorted, camera_matrix(in), distortion_coefficients(in.distortion), cv::noArray(),
      cv::noArray(),
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 1000, 1e-12));
  ASSERT_EQ(undistorted.size(), pixels.size());
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const auto ours = camera.normalised_from_pixel({pixels[i].x, pixels[i].y});
    ASSERT_TRUE(ours.has_value());
    EXPECT_NEAR((ours->x() - undistorted[i].x) * in.fx_px, 0.0, 1e-6) << pixels[i];
    EXPECT_NEAR((ours->y() - undistorted[i].y) * in.fy_px, 0.0, 1e-6) << pixels[i];
  }
}

// k1 = -0.5: r (1 - 0.5 r^2) peaks at a distorted radius of 0.544 (604 px).
// A corner 734 px from the centre has no undistorted position.
TEST(CameraModel, UndistortionFailsWhereTheModelFolds) {
  CameraIntrinsics in = distorted_intrinsics();
  in.fx_px = in.fy_px = 1111.0;
  in.cx_px = 639.5;
  in.cy_px = 359.5;
  in.distortion = {};
  in.distortion.k1 = -0.5;
  const CameraModel camera(in);
  EXPECT_FALSE(camera.normalised_from_pixel({1279.0, 719.0}).has_value());
  EXPECT_FALSE(camera.normalised_from_pixel({0.0, 0.0}).has_value());
  // 500 px out along the row is inside the monotonic range.
  const auto inside = camera.normalised_from_pixel({1139.5, 359.5});
  ASSERT_TRUE(inside.has_value());
  const double r = inside->x();
  EXPECT_NEAR(r * (1.0 - 0.5 * r * r), 500.0 / 1111.0, 1e-12);
  EXPECT_LT(r, std::sqrt(2.0 / 3.0));
}

// Pixel centres 0..w-1, each half a pixel wide either side: [-0.5, w - 0.5).
TEST(CameraModel, ContainsBoundaries) {
  const CameraModel camera(distorted_intrinsics());
  constexpr double tiny = 1e-9;
  EXPECT_TRUE(camera.contains({-0.5, -0.5}));
  EXPECT_TRUE(camera.contains({1279.5 - tiny, 719.5 - tiny}));
  EXPECT_TRUE(camera.contains({640.0, 360.0}));
  EXPECT_FALSE(camera.contains({-0.5 - tiny, 100.0}));
  EXPECT_FALSE(camera.contains({100.0, -0.5 - tiny}));
  EXPECT_FALSE(camera.contains({1279.5, 100.0}));
  EXPECT_FALSE(camera.contains({100.0, 719.5}));
  EXPECT_FALSE(camera.contains({std::nan(""), 100.0}));
}

TEST(CameraModel, FieldOfView) {
  const CameraModel camera = CameraModel::from_paper_form({kFocalM, kPpi, 1280, 720});
  const double fx = camera.intrinsics().fx_px;
  // The sensor is w pixels wide, edge to edge.
  EXPECT_NEAR(camera.horizontal_fov_deg(), 2.0 * std::atan(640.0 / fx) * 180.0 / std::numbers::pi,
              1e-12);
  EXPECT_NEAR(camera.vertical_fov_deg(), 2.0 * std::atan(360.0 / fx) * 180.0 / std::numbers::pi,
              1e-12);
  EXPECT_NEAR(camera.horizontal_fov_deg(), 59.9, 0.1);
}

}  // namespace
}  // namespace firetrack::geometry
