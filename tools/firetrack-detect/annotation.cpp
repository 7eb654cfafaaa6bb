#include "annotation.hpp"

#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace firetrack::tools {

namespace {

cv::Mat bgr_copy(const cv::Mat& frame) {
  cv::Mat copy;
  if (frame.channels() == 1) {
    cv::cvtColor(frame, copy, cv::COLOR_GRAY2BGR);
  } else {
    copy = frame.clone();
  }
  return copy;
}

void label(cv::Mat& image, const std::string& text, cv::Point at, const cv::Scalar& colour) {
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1, cv::LINE_AA);
}

}  // namespace

cv::Mat annotate_flames(const cv::Mat& frame, const vision::FlameDetection& detection,
                        const std::vector<vision::TrackedFlame>* tracked) {
  cv::Mat image = bgr_copy(frame);
  for (const auto& candidate : detection.candidates) {
    bool confirmed = false;
    if (tracked != nullptr) {
      for (const auto& flame : *tracked) {
        if (flame.confirmed && cv::norm(flame.latest.bottom_px - candidate.bottom_px) < 1e-9)
          confirmed = true;
      }
    }
    const cv::Scalar colour = confirmed ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 220, 255);
    cv::rectangle(image, candidate.bbox_px, colour, 1);
    cv::drawMarker(image, candidate.bottom_px, colour, cv::MARKER_CROSS, 12, 2);
    char text[64];
    std::snprintf(text, sizeof text, "%s %.2f", confirmed ? "FIRE" : "cand", candidate.confidence);
    label(image, text, candidate.bbox_px.tl() + cv::Point(0, -4), colour);
  }
  char header[96];
  std::snprintf(header, sizeof header, "%s  background %.0f  threshold %.0f",
                std::string(vision::describe(detection.verdict)).c_str(), detection.background_grey,
                detection.threshold_grey);
  label(image, header, cv::Point(8, 20), cv::Scalar(255, 255, 255));
  return image;
}

cv::Mat annotate_jet(const cv::Mat& frame, const cv::Point2d& nozzle_px,
                     const vision::JetDetection& detection) {
  cv::Mat image = bgr_copy(frame);
  cv::drawMarker(image, nozzle_px, cv::Scalar(255, 128, 0), cv::MARKER_TRIANGLE_UP, 16, 2);
  for (const auto& point : detection.points) cv::circle(image, point, 1, cv::Scalar(0, 0, 255), -1);
  if (detection.found) {
    const cv::Point2d start = detection.points.front();
    cv::line(image, start, detection.landing_px, cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
    cv::circle(image, detection.splash_centre_px,
               std::max(2, static_cast<int>(detection.splash_radius_px)), cv::Scalar(255, 255, 0),
               1, cv::LINE_AA);
    cv::drawMarker(image, detection.landing_px, cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 20, 2);
  }
  char header[96];
  std::snprintf(header, sizeof header, "%s  jet %s  confidence %.2f",
                std::string(vision::describe(detection.verdict)).c_str(),
                detection.found ? "found" : "not found", detection.confidence);
  label(image, header, cv::Point(8, 20), cv::Scalar(255, 255, 255));
  return image;
}

}  // namespace firetrack::tools
