// Sensor and optics effects on a whole frame: horizontal motion blur, the
// exposure gain (clipping at 255) and additive Gaussian read noise.

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "firetrack/synthetic/drawing.hpp"

namespace firetrack::synthetic::drawing {
namespace {

// A symmetric horizontal kernel of length `length` pixels (fractional ends),
// so that the blur does not shift the image.
void motion_blur(cv::Mat& frame, double length) {
  const int taps = 2 * static_cast<int>(std::ceil((length - 1.0) / 2.0)) + 1;
  if (taps < 3) {
    return;
  }
  cv::Mat kernel(1, taps, CV_32F, cv::Scalar(1.0));
  const double end = (length - (taps - 2)) / 2.0;
  kernel.at<float>(0, 0) = static_cast<float>(end);
  kernel.at<float>(0, taps - 1) = static_cast<float>(end);
  kernel /= length;
  cv::filter2D(frame, frame, -1, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
}

}  // namespace

void apply_imaging(cv::Mat& frame, const Imaging& imaging, int frame_index, std::uint64_t seed) {
  if (imaging.motion_blur_px > 1.0) {
    motion_blur(frame, imaging.motion_blur_px);
  }
  const auto gain = static_cast<float>(std::max(imaging.exposure_gain, 0.0));
  const auto sigma = static_cast<float>(std::max(imaging.noise_sigma, 0.0));
  if (gain == 1.0F && sigma == 0.0F) {
    return;
  }
  if (sigma == 0.0F) {
    frame.convertTo(frame, -1, gain);  // saturating
    return;
  }
  // Row by row, with OpenCV's vectorised primitives: value * gain + sigma *
  // (a window of the unit-normal table), rounded and clipped to 0..255.
  const auto& table = unit_normal_table();
  constexpr int kChunk = 4096;  // values drawn from one window of the table
  const auto span = static_cast<int>(table.size() - kChunk);
  const int values = frame.cols * frame.channels();
  cv::RNG rng = make_rng(seed, Stream::sensor_noise, static_cast<std::uint64_t>(frame_index));
  cv::Mat work(1, std::min(values, kChunk), CV_32F);
  for (int y = 0; y < frame.rows; ++y) {
    auto* row = frame.ptr<std::uint8_t>(y);
    for (int start = 0; start < values; start += kChunk) {
      const int count = std::min(kChunk, values - start);
      cv::Mat pixels(1, count, CV_8U, row + start);
      const cv::Mat noise(1, count, CV_32F,
                          const_cast<float*>(table.data() + rng.uniform(0, span)));
      cv::Mat w = work.colRange(0, count);
      pixels.convertTo(w, CV_32F, gain);
      cv::scaleAdd(noise, sigma, w, w);
      w.convertTo(pixels, CV_8U);
    }
  }
}

}  // namespace firetrack::synthetic::drawing
