#pragma once
// Measurements on rendered frames shared by the generator's tests.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace firetrack::synthetic::test {

// The paper's grey value D (eq 10) of a BGR pixel.
inline double grey_of(const cv::Vec3b& p) { return 0.114 * p[0] + 0.587 * p[1] + 0.299 * p[2]; }

// The paper's chromatic aberration C (eq 11).
inline double colour_difference(const cv::Vec3d& a, const cv::Vec3d& b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

// The pixel nearest p, the nearest edge pixel for points outside.
inline cv::Vec3d pixel_at(const cv::Mat& bgr, cv::Point2d p) {
  const int x = std::clamp(static_cast<int>(std::lround(p.x)), 0, bgr.cols - 1);
  const int y = std::clamp(static_cast<int>(std::lround(p.y)), 0, bgr.rows - 1);
  const cv::Vec3b v = bgr.at<cv::Vec3b>(y, x);
  return {static_cast<double>(v[0]), static_cast<double>(v[1]), static_cast<double>(v[2])};
}

inline double grey_at(const cv::Mat& bgr, cv::Point2d p) {
  const cv::Vec3d v = pixel_at(bgr, p);
  return 0.114 * v[0] + 0.587 * v[1] + 0.299 * v[2];
}

// Mean BGR and grey over the pixels of a disc.
struct DiscMean {
  cv::Vec3d bgr;
  double grey = 0.0;
  double grey_sigma = 0.0;
};

inline DiscMean disc_mean(const cv::Mat& bgr, cv::Point2d centre, double radius) {
  cv::Mat mask(bgr.size(), CV_8U, cv::Scalar(0));
  cv::circle(
      mask,
      cv::Point(static_cast<int>(std::lround(centre.x)), static_cast<int>(std::lround(centre.y))),
      static_cast<int>(std::lround(radius)), cv::Scalar(255), cv::FILLED);
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Scalar mean;
  cv::Scalar sigma;
  cv::meanStdDev(grey, mean, sigma, mask);
  const cv::Scalar m = cv::mean(bgr, mask);
  return {{m[0], m[1], m[2]}, mean[0], sigma[0]};
}

// The pixels at or above `threshold` (CV_8UC1 in, CV_8U 0/255 out).
inline cv::Mat bright_mask(const cv::Mat& grey, double threshold) {
  cv::Mat mask;
  cv::compare(grey, cv::Scalar(threshold), mask, cv::CMP_GE);
  return mask;
}

// The rows and columns of the mask's non-zero pixels.
struct MaskExtent {
  int count = 0;
  int top = 0;
  int bottom = -1;
  cv::Rect bbox;
  // The mean column of the pixels in the lowest `rows` rows.
  double base_centre_x(const cv::Mat& mask, int rows) const {
    double sum = 0.0;
    int n = 0;
    for (int y = std::max(top, bottom - rows + 1); y <= bottom; ++y) {
      for (int x = 0; x < mask.cols; ++x) {
        if (mask.at<std::uint8_t>(y, x) != 0) {
          sum += x;
          ++n;
        }
      }
    }
    return n > 0 ? sum / n : -1.0;
  }
};

inline MaskExtent extent_of(const cv::Mat& mask) {
  MaskExtent e;
  e.count = cv::countNonZero(mask);
  if (e.count == 0) {
    return e;
  }
  e.bbox = cv::boundingRect(mask);
  e.top = e.bbox.y;
  e.bottom = e.bbox.y + e.bbox.height - 1;
  return e;
}

// Number of mask pixels in one row.
inline int row_width(const cv::Mat& mask, int row) { return cv::countNonZero(mask.row(row)); }

}  // namespace firetrack::synthetic::test
