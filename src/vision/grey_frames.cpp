#include "grey_frames.hpp"

#include <opencv2/imgproc.hpp>

namespace firetrack::vision {

cv::Size reduced_size(cv::Size frame_size, int reduction) {
  if (reduction > 1 && frame_size.width >= 2 * reduction && frame_size.height >= 2 * reduction) {
    return {frame_size.width / reduction, frame_size.height / reduction};
  }
  return frame_size;
}

GreyFrames make_grey_frames(const cv::Mat& frame, int reduction, cv::Mat& grey_buffer,
                            cv::Mat& reduced) {
  GreyFrames frames;
  frames.full = &frame;
  if (frame.channels() == 3) {
    cv::cvtColor(frame, grey_buffer, cv::COLOR_BGR2GRAY);
    frames.full = &grey_buffer;
  }
  const cv::Mat& grey = *frames.full;
  const cv::Size reduced_to = reduced_size(grey.size(), reduction);
  if (reduced_to != grey.size()) {
    cv::resize(grey, reduced, reduced_to, 0, 0, cv::INTER_AREA);
  } else {
    grey.copyTo(reduced);
  }
  frames.scale = static_cast<double>(grey.cols) / reduced.cols;
  return frames;
}

}  // namespace firetrack::vision
