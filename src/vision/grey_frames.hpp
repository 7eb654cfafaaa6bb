#pragma once
// The two views both detectors start from: the frame in grey at full
// resolution (eq 10's weights for BGR, which are OpenCV's) and a copy
// reduced by an integer factor for finding regions quickly.

#include <opencv2/core.hpp>

namespace firetrack::vision {

struct GreyFrames {
  const cv::Mat* full = nullptr;  // the frame itself when it is grey, else grey_buffer
  double scale = 1.0;             // full-resolution pixels per reduced pixel
};

// The reduced copy's size for a frame of frame_size: each side divided by
// the reduction, or the frame's own size where that would leave fewer than
// 2 pixels a side.
cv::Size reduced_size(cv::Size frame_size, int reduction);

// frame must be CV_8UC1 or CV_8UC3. The buffers are reused between calls.
GreyFrames make_grey_frames(const cv::Mat& frame, int reduction, cv::Mat& grey_buffer,
                            cv::Mat& reduced);

}  // namespace firetrack::vision
