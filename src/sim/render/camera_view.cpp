// The true camera's pose and lens for one frame, and its cached pixel rays.

#include "camera_view.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>

namespace firetrack::sim::render {
namespace {

// Points nearer than this in front of the lens are not drawn.
constexpr double kNearM = 0.02;
// Share of the field's extent added on each side: drawing reaches a little
// past the image edges, so that shapes are clipped by the image, not cut short.
constexpr double kFieldMargin = 0.15;
// A pixel whose undistorted ray does not project back to it within this
// lies where the lens's polynomial has no inverse.
constexpr double kRoundTripPx = 1e-3;
const cv::TermCriteria kUndistortCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100,
                                          1e-14);

// Undistorted normalised coordinates of many pixels at once, NaN where
// undistortion does not come back to the pixel.
std::vector<cv::Point2d> undistorted(const TrueCamera& camera,
                                     const std::vector<cv::Point2d>& pixels) {
  const TrueLens& lens = camera.lens();
  std::vector<cv::Point2d> normalised;
  cv::undistortPoints(pixels, normalised, lens.camera_matrix,
                      cv::Mat(lens.distortion, true).reshape(1, 1), cv::noArray(), cv::noArray(),
                      kUndistortCriteria);
  std::vector<cv::Point3d> rays(normalised.size());
  for (std::size_t i = 0; i < normalised.size(); ++i) {
    rays[i] = {normalised[i].x, normalised[i].y, 1.0};
  }
  std::vector<cv::Point2d> back;
  camera.pixels_from_normalised(rays, back);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < normalised.size(); ++i) {
    if (!(cv::norm(back[i] - pixels[i]) <= kRoundTripPx)) normalised[i] = {nan, nan};
  }
  return normalised;
}

void fill_rays(const TrueCamera& camera, cv::Size size,
               double (*position)(int index, int count, int full), int full_width, int full_height,
               bool inverse, cv::Mat& out_x, cv::Mat& out_y, cv::Mat& out_norm) {
  out_x.create(size, CV_32F);
  out_y.create(size, CV_32F);
  out_norm.create(size, CV_32F);
  std::vector<cv::Point2d> pixels;
  pixels.reserve(static_cast<std::size_t>(size.area()));
  for (int row = 0; row < size.height; ++row) {
    const double v = position(row, size.height, full_height);
    for (int column = 0; column < size.width; ++column) {
      pixels.emplace_back(position(column, size.width, full_width), v);
    }
  }
  const std::vector<cv::Point2d> normalised = undistorted(camera, pixels);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::size_t at = 0;
  for (int row = 0; row < size.height; ++row) {
    auto* x = out_x.ptr<float>(row);
    auto* y = out_y.ptr<float>(row);
    auto* inv = out_norm.ptr<float>(row);
    for (int column = 0; column < size.width; ++column, ++at) {
      const cv::Point2d n = normalised[at];
      if (std::isnan(n.x)) {
        x[column] = nan;
        y[column] = nan;
        inv[column] = nan;
        continue;
      }
      x[column] = static_cast<float>(n.x);
      y[column] = static_cast<float>(n.y);
      const double norm = std::sqrt(n.x * n.x + n.y * n.y + 1.0);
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

bool RayMap::matches(const TrueLens& other) const {
  return !normalised_x.empty() && lens.size == other.size &&
         lens.camera_matrix == other.camera_matrix && lens.distortion == other.distortion;
}

void build_ray_map(const TrueCamera& camera, RayMap& map) {
  map.lens = camera.lens();
  const cv::Size full = map.lens.size;
  const cv::Size low((full.width + RayMap::kLowResFactor - 1) / RayMap::kLowResFactor,
                     (full.height + RayMap::kLowResFactor - 1) / RayMap::kLowResFactor);
  fill_rays(camera, full, full_position, full.width, full.height, false, map.normalised_x,
            map.normalised_y, map.norm);
  fill_rays(camera, low, low_position, full.width, full.height, true, map.low_normalised_x,
            map.low_normalised_y, map.low_inverse_norm);

  // The field: the normalised extent of the image's outer edges.
  std::vector<cv::Point2d> edge;
  const double right = full.width - 0.5;
  const double bottom = full.height - 0.5;
  for (int column = 0; column <= full.width; ++column) {
    edge.emplace_back(column - 0.5, -0.5);
    edge.emplace_back(column - 0.5, bottom);
  }
  for (int row = 0; row <= full.height; ++row) {
    edge.emplace_back(-0.5, row - 0.5);
    edge.emplace_back(right, row - 0.5);
  }
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector2d hi = -lo;
  for (const cv::Point2d& n : undistorted(camera, edge)) {
    if (std::isnan(n.x)) continue;
    lo = lo.cwiseMin(Eigen::Vector2d(n.x, n.y));
    hi = hi.cwiseMax(Eigen::Vector2d(n.x, n.y));
  }
  if (!(hi.x() > lo.x() && hi.y() > lo.y())) {
    lo.setZero();
    hi.setZero();
  }
  const Eigen::Vector2d margin = kFieldMargin * (hi - lo);
  map.field_min = lo - margin;
  map.field_max = hi + margin;
}

CameraView::CameraView(const TrueCamera& camera, const geometry::JointAngles& joints,
                       const RayMap& rays)
    : camera_(&camera), rays_(&rays) {
  const TruePose pose = camera.pose(joints);
  rotation_ = pose.world_from_camera;
  centre_m_ = pose.centre_m;
  const cv::Matx33d& k = camera.lens().camera_matrix;
  focal_px_ = 0.5 * (k(0, 0) + k(1, 1));
  size_ = camera.lens().size;
}

bool CameraView::in_field(const Eigen::Vector2d& n) const {
  return n.x() >= rays_->field_min.x() && n.x() <= rays_->field_max.x() &&
         n.y() >= rays_->field_min.y() && n.y() <= rays_->field_max.y();
}

cv::Point2d CameraView::pixel_from_normalised(const Eigen::Vector2d& normalised) const {
  std::vector<cv::Point2d> pixel;
  camera_->pixels_from_normalised({{normalised.x(), normalised.y(), 1.0}}, pixel);
  return pixel.at(0);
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
