#include "overlay.hpp"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>

#include "firetrack/app/records/snapshot_marks.hpp"

namespace firetrack::app::liveview {
namespace {

namespace colours = records::colours;

bool finite(const cv::Point2d& point) { return std::isfinite(point.x) && std::isfinite(point.y); }

cv::Point pixel(const cv::Point2d& point) {
  return {static_cast<int>(std::lround(point.x)), static_cast<int>(std::lround(point.y))};
}

// Line widths and text sizes for the frame's size: readable at 360 and at
// 1080 lines.
double scale_of(const cv::Mat& canvas) { return std::max(1.0, canvas.rows / 480.0); }

void draw_flames(const CycleCopy& copy, cv::Mat& canvas, double scale) {
  const int thickness = static_cast<int>(std::lround(2 * scale));
  for (const FlameMark& flame : copy.flames) {
    cv::rectangle(canvas, flame.box_px, colours::fire, thickness);
    if (finite(flame.base_px)) {
      cv::drawMarker(canvas, pixel(flame.base_px), colours::fire, cv::MARKER_TILTED_CROSS,
                     static_cast<int>(10 * scale), thickness);
    }
  }
}

void draw_jet(const CycleCopy& copy, cv::Mat& canvas, double scale) {
  const int thickness = static_cast<int>(std::lround(2 * scale));
  for (std::size_t i = 1; i < copy.jet_points.size(); ++i) {
    if (!finite(copy.jet_points[i - 1]) || !finite(copy.jet_points[i])) continue;
    cv::line(canvas, pixel(copy.jet_points[i - 1]), pixel(copy.jet_points[i]), colours::water,
             thickness, cv::LINE_AA);
  }
  if (copy.splash_radius_px > 0.0 && finite(copy.splash_centre_px)) {
    cv::circle(canvas, pixel(copy.splash_centre_px),
               static_cast<int>(std::lround(copy.splash_radius_px)), colours::water, 1,
               cv::LINE_AA);
  }
  if (finite(copy.landing_px) && (copy.jet_found || !copy.jet_points.empty())) {
    // Filled where found; a ring for the best candidate of a frame without one.
    cv::circle(canvas, pixel(copy.landing_px), static_cast<int>(8 * scale), colours::water,
               copy.jet_found ? cv::FILLED : thickness, cv::LINE_AA);
  }
  if (copy.predicted_nozzle_px && finite(*copy.predicted_nozzle_px)) {
    cv::drawMarker(canvas, pixel(*copy.predicted_nozzle_px), colours::estimate, cv::MARKER_CROSS,
                   static_cast<int>(14 * scale), thickness);
  }
}

// The filter the camera reports for the exposure: a frame taken while it
// moved is neither kind.
const char* filter_caption(hal::FilterPosition filter) {
  switch (filter) {
    case hal::FilterPosition::ir_in:
      return "IR";
    case hal::FilterPosition::visible:
      return "visible";
    case hal::FilterPosition::moving:
      return "filter moving";
    case hal::FilterPosition::unknown:
      break;
  }
  return "filter unknown";
}

void draw_caption(const CycleCopy& copy, cv::Mat& canvas, double scale) {
  const control::ControllerStatus& status = copy.status;
  char text[160];
  std::snprintf(text, sizeof text, "%s  %s  #%llu  az %.1f el %.1f%s%s",
                std::string(control::name(status.state)).c_str(), filter_caption(copy.frame_filter),
                static_cast<unsigned long long>(copy.frame_sequence), status.joints.theta1_deg,
                status.joints.theta2_deg, status.valve_open ? "  WATER" : "",
                status.fault ? "  FAULT" : "");
  const double font_scale = 0.5 * scale;
  const int thickness = static_cast<int>(std::lround(scale));
  int baseline = 0;
  const cv::Size size =
      cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font_scale, thickness, &baseline);
  const int margin = static_cast<int>(4 * scale);
  cv::rectangle(canvas,
                cv::Rect(0, 0, size.width + 2 * margin, size.height + baseline + 2 * margin),
                cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(canvas, text, cv::Point(margin, margin + size.height), cv::FONT_HERSHEY_SIMPLEX,
              font_scale, colours::info, thickness, cv::LINE_AA);
}

}  // namespace

void draw_overlay(const CycleCopy& copy, cv::Mat& canvas) {
  if (copy.pixels.empty()) {
    // No frame: nothing to draw on (cvtColor would throw on it).
    canvas.release();
    return;
  }
  if (copy.pixels.channels() == 1) {
    cv::cvtColor(copy.pixels, canvas, cv::COLOR_GRAY2BGR);
  } else {
    copy.pixels.copyTo(canvas);
  }
  const double scale = scale_of(canvas);
  draw_flames(copy, canvas, scale);
  draw_jet(copy, canvas, scale);
  draw_caption(copy, canvas, scale);
}

}  // namespace firetrack::app::liveview
