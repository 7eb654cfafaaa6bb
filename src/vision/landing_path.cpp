#include "landing_path.hpp"

#include <algorithm>
#include <cmath>

namespace firetrack::vision::detail {

namespace {

constexpr std::size_t kMinPoints = 8;

// Least squares offset = q0 + q1 a + q2 a^2 over the points whose residual
// from `previous` is at most max_residual (all of them without a previous
// fit). a is scaled by a_scale to keep the normal equations well
// conditioned. Returns the number of points used, 0 when singular.
std::size_t fit_quadratic(const std::vector<cv::Point2d>& points, std::size_t count,
                          const JetPath* previous, double max_residual, JetPath& path) {
  double a_scale = 1.0;
  for (std::size_t i = 0; i < count; ++i) {
    a_scale = std::max(a_scale, std::abs(path.along_of(points[i])));
  }
  double m[3][3] = {};
  double r[3] = {};
  std::size_t used = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double a = path.along_of(points[i]);
    const double o = path.offset_of(points[i]);
    if (previous != nullptr && std::abs(o - previous->offset(a)) > max_residual) continue;
    const double x = a / a_scale;
    const double powers[3] = {1.0, x, x * x};
    for (int row = 0; row < 3; ++row) {
      for (int column = 0; column < 3; ++column) m[row][column] += powers[row] * powers[column];
      r[row] += powers[row] * o;
    }
    ++used;
  }
  if (used < kMinPoints) return 0;
  // Cramer's rule: a 3x3 system, solved once or twice per frame.
  const auto det3 = [](const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
           a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  const double determinant = det3(m);
  if (std::abs(determinant) < 1e-12) return 0;
  double q[3];
  for (int unknown = 0; unknown < 3; ++unknown) {
    double replaced[3][3];
    for (int row = 0; row < 3; ++row) {
      for (int column = 0; column < 3; ++column) {
        replaced[row][column] = column == unknown ? r[row] : m[row][column];
      }
    }
    q[unknown] = det3(replaced) / determinant;
  }
  path.q0 = q[0];
  path.q1 = q[1] / a_scale;
  path.q2 = q[2] / (a_scale * a_scale);
  double squares = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const double a = path.along_of(points[i]);
    const double o = path.offset_of(points[i]);
    if (previous != nullptr && std::abs(o - previous->offset(a)) > max_residual) continue;
    squares += (o - path.offset(a)) * (o - path.offset(a));
  }
  path.rms_px = std::sqrt(squares / static_cast<double>(used));
  return used;
}

}  // namespace

cv::Point2d JetPath::tangent(double a) const {
  const cv::Point2d t = along + (q1 + 2.0 * q2 * a) * normal;
  return t * (1.0 / std::hypot(t.x, t.y));
}

cv::Point2d JetPath::across(double a) const {
  const cv::Point2d t = tangent(a);
  return {-t.y, t.x};
}

bool fit_jet_path(const std::vector<cv::Point2d>& points, std::size_t count,
                  const cv::Point2d& direction, JetPath& path) {
  count = std::min(count, points.size());
  const double norm = std::hypot(direction.x, direction.y);
  if (count < kMinPoints || norm < 1e-9) return false;
  path.origin = points.front();
  path.along = direction * (1.0 / norm);
  path.normal = {-path.along.y, path.along.x};
  if (fit_quadratic(points, count, nullptr, 0.0, path) == 0) return false;
  // Twice: drop the points well off the fit, fit again.
  for (int round = 0; round < 2; ++round) {
    const JetPath previous = path;
    const double max_residual = std::max(1.5, 3.0 * previous.rms_px);
    if (fit_quadratic(points, count, &previous, max_residual, path) == 0) {
      path = previous;
      break;
    }
  }
  return true;
}

}  // namespace firetrack::vision::detail
