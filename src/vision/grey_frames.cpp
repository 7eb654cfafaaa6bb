#include "grey_frames.hpp"

#include <opencv2/imgproc.hpp>

namespace firetrack::vision {

GreyFrames make_grey_frames(const cv::Mat& frame, int reduction, cv::Mat& grey_buffer,
                            cv::Mat& reduced) {
  GreyFrames frames;
  frames.full = &frame;
  if (frame.channels() == 3) {
    cv::cvtColor(frame, grey_buffer, cv::COLOR_BGR2GRAY);
    frames.full = &grey_buffer;
  }
  const cv::Mat& grey = *frames.full;
  if (reduction > 1 && grey.cols >= 2 * reduction && grey.rows >= 2 * reduction) {
    cv::resize(grey, reduced, cv::Size(grey.cols / reduction, grey.rows / reduction), 0, 0,
               cv::INTER_AREA);
  } else {
    grey.copyTo(reduced);
  }
  frames.scale = static_cast<double>(grey.cols) / reduced.cols;
  return frames;
}

}  // namespace firetrack::vision
