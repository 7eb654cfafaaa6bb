#pragma once
// Detections drawn on a copy of the frame, for a person to look at.

#include <opencv2/core.hpp>

#include "firetrack/vision/flame_detector.hpp"
#include "firetrack/vision/flame_tracker.hpp"
#include "firetrack/vision/landing_detector.hpp"

namespace firetrack::tools {

// BGR copy of `frame` with each candidate's box, base point and confidence;
// confirmed flames (from `tracked`, may be null) in red, others in yellow.
cv::Mat annotate_flames(const cv::Mat& frame, const vision::FlameDetection& detection,
                        const std::vector<vision::TrackedFlame>* tracked);

// BGR copy with the trace points, the fitted line, the landing point and
// the splash circle.
cv::Mat annotate_jet(const cv::Mat& frame, const cv::Point2d& nozzle_px,
                     const vision::JetDetection& detection);

}  // namespace firetrack::tools
