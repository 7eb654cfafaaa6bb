// The true camera's pose and lens for one frame, and its cached pixel rays.

#include "camera_view.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace firetrack::sim::render {
namespace {

// Points nearer than this in front of the lens are not drawn.
constexpr double kNearM = 0.02;
// Share of the field's extent added on each side: drawing reaches a little
// past the image edges, so that shapes are clipped by the image, not cut short.
constexpr double kFieldMargin = 0.15;

void fill_rays(const geometry::CameraModel& camera, cv::Size size,
               double (*position)(int index, int count, int full), int full_width, int full_height,
               bool inverse, cv::Mat& out_x, cv::Mat& out_y, cv::Mat& out_norm) {
  out_x.create(size, CV_32F);
  out_y.create(size, CV_32F);
  out_norm.create(size, CV_32F);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int row = 0; row < size.height; ++row) {
    auto* x = out_x.ptr<float>(row);
    auto* y = out_y.ptr<float>(row);
    auto* inv = out_norm.ptr<float>(row);
    const double v = position(row, size.height, full_height);
    for (int column = 0; column < size.width; ++column) {
      const double u = position(column, size.width, full_width);
      const std::optional<Eigen::Vector2d> n = camera.normalised_from_pixel({u, v});
      if (!n) {
        x[column] = nan;
        y[column] = nan;
        inv[column] = nan;
        continue;
      }
      x[column] = static_cast<float>(n->x());
      y[column] = static_cast<float>(n->y());
      const double norm = std::sqrt(n->squaredNorm() + 1.0);
      inv[column] = static_cast<float>(inverse ? 1.0 / norm : norm);
    }
  }
}

double full_position(int index, int /*count*/, int /*full*/) { return index; }

// Where cv::resize(INTER_LINEAR) puts a coarse pixel's value in the full image.
double low_position(int index, int count, int full) {
  return (index + 0.5) * static_cast<double>(full) / count - 0.5;
}

}  // namespace

bool RayMap::matches(const geometry::CameraIntrinsics& o) const {
  const auto& i = intrinsics;
  const auto& a = i.distortion;
  const auto& b = o.distortion;
  return !normalised_x.empty() && i.fx_px == o.fx_px && i.fy_px == o.fy_px && i.cx_px == o.cx_px &&
         i.cy_px == o.cy_px && i.width_px == o.width_px && i.height_px == o.height_px &&
         a.k1 == b.k1 && a.k2 == b.k2 && a.p1 == b.p1 && a.p2 == b.p2 && a.k3 == b.k3;
}

void build_ray_map(const geometry::CameraModel& camera, RayMap& map) {
  const auto& in = camera.intrinsics();
  map.intrinsics = in;
  const cv::Size full(in.width_px, in.height_px);
  const cv::Size low((full.width + RayMap::kLowResFactor - 1) / RayMap::kLowResFactor,
                     (full.height + RayMap::kLowResFactor - 1) / RayMap::kLowResFactor);
  fill_rays(camera, full, full_position, full.width, full.height, false, map.normalised_x,
            map.normalised_y, map.norm);
  fill_rays(camera, low, low_position, full.width, full.height, true, map.low_normalised_x,
            map.low_normalised_y, map.low_inverse_norm);

  // The field: the normalised extent of the image's outer edges.
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector2d hi = -lo;
  auto include = [&](double u, double v) {
    if (const auto n = camera.normalised_from_pixel({u, v})) {
      lo = lo.cwiseMin(*n);
      hi = hi.cwiseMax(*n);
    }
  };
  const double right = full.width - 0.5;
  const double bottom = full.height - 0.5;
  for (int column = 0; column <= full.width; ++column) {
    include(column - 0.5, -0.5);
    include(column - 0.5, bottom);
  }
  for (int row = 0; row <= full.height; ++row) {
    include(-0.5, row - 0.5);
    include(right, row - 0.5);
  }
  if (!(hi.x() > lo.x() && hi.y() > lo.y())) {
    lo.setZero();
    hi.setZero();
  }
  const Eigen::Vector2d margin = kFieldMargin * (hi - lo);
  map.field_min = lo - margin;
  map.field_max = hi + margin;
}

CameraView::CameraView(const geometry::GroundLocaliser& truth, const geometry::JointAngles& joints,
                       const RayMap& rays)
    : camera_(&truth.camera()), rays_(&rays) {
  const Eigen::Isometry3d pose = truth.kinematics().ground_from_camera(joints);
  rotation_ = pose.linear();
  centre_m_ = pose.translation();
  const auto& in = camera_->intrinsics();
  focal_px_ = 0.5 * (in.fx_px + in.fy_px);
  size_ = cv::Size(in.width_px, in.height_px);
}

bool CameraView::in_field(const Eigen::Vector2d& n) const {
  return n.x() >= rays_->field_min.x() && n.x() <= rays_->field_max.x() &&
         n.y() >= rays_->field_min.y() && n.y() <= rays_->field_max.y();
}

cv::Point2d CameraView::pixel_from_normalised(const Eigen::Vector2d& normalised) const {
  const Eigen::Vector2d p = camera_->pixel_from_normalised(normalised);
  return {p.x(), p.y()};
}

std::optional<ImagePoint> CameraView::project_camera_point(const Eigen::Vector3d& p) const {
  if (!(p.z() > kNearM)) {
    return std::nullopt;
  }
  const Eigen::Vector2d n(p.x() / p.z(), p.y() / p.z());
  if (!in_field(n)) {
    return std::nullopt;
  }
  return ImagePoint{pixel_from_normalised(n), p.z()};
}

}  // namespace firetrack::sim::render
