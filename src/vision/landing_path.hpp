#pragma once
// The jet's path beyond what the trace followed: a parabola in the frame of
// eq 13's fitted line, fitted to the coherent jet's trace points. A jet
// bowed by wind is a parabola about its chord, and very nearly one about
// the fitted line. Internal to the landing detector.

#include <cstddef>
#include <opencv2/core.hpp>
#include <vector>

namespace firetrack::vision::detail {

struct JetPath {
  cv::Point2d origin;            // the first trace point (at the nozzle)
  cv::Point2d along{1.0, 0.0};   // unit, nozzle toward the jet's end
  cv::Point2d normal{0.0, 1.0};  // unit, along turned by +90 degrees
  // Offset from the line, across it, at distance a along it:
  // q0 + q1 a + q2 a^2.
  double q0 = 0.0;
  double q1 = 0.0;
  double q2 = 0.0;
  double rms_px = 0.0;  // the fit's residual over the points it kept

  double offset(double a) const { return q0 + (q1 + q2 * a) * a; }
  cv::Point2d at(double a) const { return origin + a * along + offset(a) * normal; }
  double along_of(const cv::Point2d& p) const { return (p - origin).dot(along); }
  double offset_of(const cv::Point2d& p) const { return (p - origin).dot(normal); }
  // Unit vectors along the path's tangent at a, and across it (+90 degrees).
  cv::Point2d tangent(double a) const;
  cv::Point2d across(double a) const;
};

// Fits the path to points[0 .. count), heading along `direction` (from the
// nozzle). Points the trace took off the stream (a droplet, a bright speck)
// are dropped when they lie well off a first fit. False with fewer than 8
// points left.
bool fit_jet_path(const std::vector<cv::Point2d>& points, std::size_t count,
                  const cv::Point2d& direction, JetPath& path);

}  // namespace firetrack::vision::detail
