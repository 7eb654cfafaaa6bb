#pragma once
// Draws a snapshot for a person: the frame in colour, the marks over it,
// the caption on a band below it (so that it hides nothing).

#include <opencv2/core/mat.hpp>
#include <string>

#include "firetrack/app/records/snapshot_marks.hpp"

namespace firetrack::app::records::detail {

// 8-bit images with 1, 3 (BGR) or 4 (BGRA) channels.
bool snapshot_image_usable(const cv::Mat& image);

// Fills `canvas` (reusing its buffer) from a usable image.
void annotate(const cv::Mat& image, const SnapshotMarks& marks, const std::string& caption,
              cv::Mat& canvas);

}  // namespace firetrack::app::records::detail
