#pragma once
// The true camera for one frame: its pose at the joints' true angles and
// its lens (sim::TrueCamera, through OpenCV), for projecting world points
// onto the image and casting each pixel's ray onto the ground.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "firetrack/sim/true_camera.hpp"

namespace firetrack::sim::render {

// Every pixel's ray, undistorted (cv::undistortPoints), as normalised
// coordinates (x/z, y/z) and the length of (x, y, 1) (its inverse on the
// coarse grid): fixed per lens, so cached per camera.
// Also a coarse grid of the same at every kLowResFactor-th pixel, laid out
// as cv::resize(INTER_LINEAR) expects when it scales the grid back up.
struct RayMap {
  static constexpr int kLowResFactor = 4;

  TrueLens lens;         // the lens these rays belong to
  cv::Mat normalised_x;  // CV_32F, NaN where the lens has no inverse
  cv::Mat normalised_y;
  cv::Mat norm;
  cv::Mat low_normalised_x;  // the coarse grid
  cv::Mat low_normalised_y;
  cv::Mat low_inverse_norm;
  // The image's extent in normalised coordinates, with a margin: points
  // outside it are out of view, and there the distortion model (a
  // polynomial) would fold them back onto the sensor.
  Eigen::Vector2d field_min = Eigen::Vector2d::Zero();
  Eigen::Vector2d field_max = Eigen::Vector2d::Zero();

  bool matches(const TrueLens& other) const;
};

void build_ray_map(const TrueCamera& camera, RayMap& map);

struct ImagePoint {
  cv::Point2d pixel_px;
  double depth_m = 0.0;  // along the optical axis
};

class CameraView {
 public:
  CameraView(const TrueCamera& camera, const geometry::JointAngles& joints, const RayMap& rays);

  Eigen::Vector3d camera_from_world(const Eigen::Vector3d& point_m) const {
    return rotation_.transpose() * (point_m - centre_m_);
  }
  // The pixel of a point given in the camera frame, or nullopt where it lies
  // behind the camera or outside the lens's field.
  std::optional<ImagePoint> project_camera_point(const Eigen::Vector3d& point_camera_m) const;
  std::optional<ImagePoint> project(const Eigen::Vector3d& point_m) const {
    return project_camera_point(camera_from_world(point_m));
  }
  bool in_field(const Eigen::Vector2d& normalised) const;
  cv::Point2d pixel_from_normalised(const Eigen::Vector2d& normalised) const;
  // Many at once (x/z, y/z, 1 each): one call into OpenCV.
  void pixels_from_normalised(const std::vector<cv::Point3d>& rays,
                              std::vector<cv::Point2d>& pixels) const {
    camera_->pixels_from_normalised(rays, pixels);
  }

  // Columns: the camera frame's axes in the world frame.
  const Eigen::Matrix3d& world_from_camera_rotation() const { return rotation_; }
  const Eigen::Vector3d& centre_m() const { return centre_m_; }
  double focal_px() const { return focal_px_; }
  cv::Size size() const { return size_; }
  const RayMap& rays() const { return *rays_; }

 private:
  const TrueCamera* camera_;
  const RayMap* rays_;
  Eigen::Matrix3d rotation_;
  Eigen::Vector3d centre_m_;
  double focal_px_ = 1.0;
  cv::Size size_;
};

}  // namespace firetrack::sim::render
