#pragma once
// What to draw on a snapshot, in the image's pixels. Drawn by the records'
// own thread, never by the caller's. Colours are BGR; marks with a
// coordinate that is not finite are skipped.

#include <opencv2/core/types.hpp>
#include <string>
#include <vector>

namespace firetrack::app::records {

namespace colours {
inline const cv::Scalar fire{0, 0, 255};
inline const cv::Scalar water{255, 160, 0};
inline const cv::Scalar estimate{0, 220, 255};
inline const cv::Scalar info{255, 255, 255};
}  // namespace colours

struct MarkCircle {
  cv::Point2d centre_px;
  double radius_px = 10.0;
  cv::Scalar colour = colours::fire;
};

struct MarkPoint {
  cv::Point2d at_px;
  cv::Scalar colour = colours::estimate;
};

struct MarkLine {
  cv::Point2d from_px;
  cv::Point2d to_px;
  cv::Scalar colour = colours::water;
};

struct MarkText {
  cv::Point2d at_px;  // the text's bottom-left corner
  std::string text;
  cv::Scalar colour = colours::info;
};

struct SnapshotMarks {
  std::vector<MarkCircle> circles;
  std::vector<MarkPoint> points;
  std::vector<MarkLine> lines;
  std::vector<MarkText> texts;
};

}  // namespace firetrack::app::records
