#include "firetrack/geometry/camera_model.hpp"

#include <Eigen/LU>
#include <cmath>

#include "firetrack/geometry/angles.hpp"

namespace firetrack::geometry {

namespace {

constexpr int kMaxUndistortIterations = 30;
// Normalised coordinates are ~1 at the image corner; 1e-14 is far below a
// thousandth of a pixel for any real lens.
constexpr double kUndistortTolerance = 1e-14;
constexpr double kUndistortAcceptResidual = 1e-10;

// Principal point of an image whose centre lies between pixel centres 0 and
// size-1 (OpenCV's convention).
double centre_px(int size_px) { return 0.5 * (size_px - 1); }

}  // namespace

CameraModel::CameraModel(const CameraIntrinsics& intrinsics) : intrinsics_(intrinsics) {}

CameraModel CameraModel::from_paper_form(const PaperCameraForm& paper) {
  const double focal_px = paper.focal_length_m / pixel_size_m_from_ppi(paper.linear_resolution_ppi);
  CameraIntrinsics intrinsics;
  intrinsics.fx_px = focal_px;
  intrinsics.fy_px = focal_px;
  intrinsics.cx_px = centre_px(paper.width_px);
  intrinsics.cy_px = centre_px(paper.height_px);
  intrinsics.width_px = paper.width_px;
  intrinsics.height_px = paper.height_px;
  return CameraModel(intrinsics);
}

std::optional<PaperCameraForm> CameraModel::paper_form(double linear_resolution_ppi) const {
  constexpr double kRelativeTolerance = 1e-9;
  constexpr double kCentreTolerancePx = 1e-6;
  const auto& in = intrinsics_;
  if (!(linear_resolution_ppi > 0.0)) return std::nullopt;
  if (std::abs(in.fx_px - in.fy_px) > kRelativeTolerance * in.fx_px) return std::nullopt;
  if (std::abs(in.cx_px - centre_px(in.width_px)) > kCentreTolerancePx ||
      std::abs(in.cy_px - centre_px(in.height_px)) > kCentreTolerancePx) {
    return std::nullopt;
  }
  if (!in.distortion.is_zero()) return std::nullopt;
  PaperCameraForm paper;
  paper.focal_length_m = in.fx_px * pixel_size_m_from_ppi(linear_resolution_ppi);
  paper.linear_resolution_ppi = linear_resolution_ppi;
  paper.width_px = in.width_px;
  paper.height_px = in.height_px;
  return paper;
}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& undistorted) const {
  const auto& d = intrinsics_.distortion;
  const double x = undistorted.x();
  const double y = undistorted.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
          y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y};
}

Eigen::Vector2d CameraModel::pixel_from_normalised(const Eigen::Vector2d& normalised) const {
  const Eigen::Vector2d distorted = distort(normalised);
  return {intrinsics_.fx_px * distorted.x() + intrinsics_.cx_px,
          intrinsics_.fy_px * distorted.y() + intrinsics_.cy_px};
}

std::optional<Eigen::Vector2d> CameraModel::normalised_from_pixel(
    const Eigen::Vector2d& pixel_px) const {
  const Eigen::Vector2d distorted{(pixel_px.x() - intrinsics_.cx_px) / intrinsics_.fx_px,
                                  (pixel_px.y() - intrinsics_.cy_px) / intrinsics_.fy_px};
  const auto& d = intrinsics_.distortion;
  if (d.is_zero()) return distorted;

  // Newton's method on distort(x) = distorted with the analytic Jacobian.
  // OpenCV's undistortPoints uses a fixed-point iteration that stops after
  // a few steps; Newton converges to machine precision here and needs no
  // OpenCV in the geometry layer. tests/geometry compare both.
  Eigen::Vector2d estimate = distorted;
  for (int iteration = 0; iteration < kMaxUndistortIterations; ++iteration) {
    const double x = estimate.x();
    const double y = estimate.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
    const double radial_d_r2 = d.k1 + r2 * (2.0 * d.k2 + 3.0 * r2 * d.k3);
    Eigen::Matrix2d jacobian;
    jacobian(0, 0) = radial + 2.0 * x * x * radial_d_r2 + 2.0 * d.p1 * y + 6.0 * d.p2 * x;
    jacobian(0, 1) = 2.0 * x * y * radial_d_r2 + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
    jacobian(1, 0) = 2.0 * x * y * radial_d_r2 + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
    jacobian(1, 1) = radial + 2.0 * y * y * radial_d_r2 + 6.0 * d.p1 * y + 2.0 * d.p2 * x;
    // A non-positive determinant means the model folds over here: the pixel
    // has no unique undistorted position.
    if (!(jacobian.determinant() > 0.0)) return std::nullopt;
    const Eigen::Vector2d step = jacobian.inverse() * (distort(estimate) - distorted);
    estimate -= step;
    if (!estimate.allFinite()) return std::nullopt;
    if (step.norm() < kUndistortTolerance) break;
  }
  if ((distort(estimate) - distorted).norm() > kUndistortAcceptResidual) return std::nullopt;
  return estimate;
}

bool CameraModel::contains(const Eigen::Vector2d& pixel_px) const {
  return pixel_px.x() >= -0.5 && pixel_px.x() < intrinsics_.width_px - 0.5 &&
         pixel_px.y() >= -0.5 && pixel_px.y() < intrinsics_.height_px - 0.5;
}

double CameraModel::horizontal_fov_deg() const {
  return degrees_from_radians(2.0 * std::atan(0.5 * intrinsics_.width_px / intrinsics_.fx_px));
}

double CameraModel::vertical_fov_deg() const {
  return degrees_from_radians(2.0 * std::atan(0.5 * intrinsics_.height_px / intrinsics_.fy_px));
}

}  // namespace firetrack::geometry
