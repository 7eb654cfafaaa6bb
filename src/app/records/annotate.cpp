#include "annotate.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace firetrack::app::records::detail {
namespace {

// Far enough outside any frame to be a mistake; OpenCV's fixed-point
// drawing would overflow not much further out.
constexpr double kMaxCoordinatePx = 1e5;

bool drawable(const cv::Point2d& point) {
  return std::isfinite(point.x) && std::isfinite(point.y) && std::abs(point.x) < kMaxCoordinatePx &&
         std::abs(point.y) < kMaxCoordinatePx;
}

cv::Point pixel(const cv::Point2d& point) {
  return {static_cast<int>(std::lround(point.x)), static_cast<int>(std::lround(point.y))};
}

}  // namespace

bool snapshot_image_usable(const cv::Mat& image) {
  const int channels = image.channels();
  return !image.empty() && image.dims == 2 && image.depth() == CV_8U &&
         (channels == 1 || channels == 3 || channels == 4);
}

void annotate(const cv::Mat& image, const SnapshotMarks& marks, const std::string& caption,
              cv::Mat& canvas) {
  const int band_px = std::max(24, image.rows / 18);
  canvas.create(image.rows + band_px, image.cols, CV_8UC3);
  cv::Mat frame = canvas(cv::Rect(0, 0, image.cols, image.rows));
  if (image.channels() == 1) {
    cv::cvtColor(image, frame, cv::COLOR_GRAY2BGR);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, frame, cv::COLOR_BGRA2BGR);
  } else {
    image.copyTo(frame);
  }
  canvas(cv::Rect(0, image.rows, image.cols, band_px)).setTo(cv::Scalar::all(0));

  const int thickness = std::max(1, image.cols / 400);
  const double text_scale = band_px / 40.0;
  const double max_radius_px = 4.0 * std::max(image.rows, image.cols);
  for (const MarkCircle& circle : marks.circles) {
    if (!drawable(circle.centre_px) || !std::isfinite(circle.radius_px)) continue;
    const double radius_px = std::clamp(circle.radius_px, 1.0, max_radius_px);
    cv::circle(frame, pixel(circle.centre_px), static_cast<int>(std::lround(radius_px)),
               circle.colour, thickness, cv::LINE_AA);
  }
  for (const MarkPoint& point : marks.points) {
    if (!drawable(point.at_px)) continue;
    cv::drawMarker(frame, pixel(point.at_px), point.colour, cv::MARKER_CROSS, 8 + 4 * thickness,
                   thickness, cv::LINE_AA);
  }
  for (const MarkLine& line : marks.lines) {
    if (!drawable(line.from_px) || !drawable(line.to_px)) continue;
    cv::line(frame, pixel(line.from_px), pixel(line.to_px), line.colour, thickness, cv::LINE_AA);
  }
  for (const MarkText& text : marks.texts) {
    if (!drawable(text.at_px) || text.text.empty()) continue;
    cv::putText(frame, text.text, pixel(text.at_px), cv::FONT_HERSHEY_SIMPLEX, text_scale,
                text.colour, thickness, cv::LINE_AA);
  }
  if (!caption.empty()) {
    cv::putText(canvas, caption, {band_px / 4, image.rows + (band_px * 3) / 4},
                cv::FONT_HERSHEY_SIMPLEX, text_scale, colours::info, thickness, cv::LINE_AA);
  }
}

}  // namespace firetrack::app::records::detail
