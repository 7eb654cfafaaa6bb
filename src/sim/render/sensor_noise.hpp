#pragma once
// The sensor's read noise: Gaussian, of a fixed sigma, different in every
// frame yet reproducible from the seed and the frame index. Windows of the
// generator's fixed table of unit-normal samples at random offsets, scaled
// and rounded once per renderer, so that a frame costs one saturating add
// per value (no random numbers drawn per pixel).

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace firetrack::sim::render {

class SensorNoise {
 public:
  explicit SensorNoise(double sigma);
  // frame: CV_8U with any number of channels, noise added in place.
  void apply(cv::Mat& frame, std::uint64_t seed, std::uint64_t frame_index) const;

 private:
  std::vector<std::int8_t> table_;  // round(sigma * unit normal), clipped to +-127
};

}  // namespace firetrack::sim::render
