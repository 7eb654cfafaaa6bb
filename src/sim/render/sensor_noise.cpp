// Sensor noise from a pre-scaled table of normal samples.

#include "sensor_noise.hpp"

#include <algorithm>
#include <cmath>

#include "firetrack/synthetic/drawing.hpp"

namespace firetrack::sim::render {
namespace {

namespace syn = synthetic::drawing;

constexpr int kChunk = 4096;  // values taken from one window of the table

}  // namespace

SensorNoise::SensorNoise(double sigma) {
  if (!(sigma > 0.0)) {
    return;
  }
  const std::vector<float>& unit = syn::unit_normal_table();
  table_.resize(unit.size());
  std::transform(unit.begin(), unit.end(), table_.begin(), [sigma](float n) {
    // Rounding the noise and adding it to an integer pixel rounds the sum.
    return static_cast<std::int8_t>(std::clamp(std::lround(sigma * n), -127L, 127L));
  });
}

void SensorNoise::apply(cv::Mat& frame, std::uint64_t seed, std::uint64_t frame_index) const {
  if (table_.empty() || frame.empty()) {
    return;
  }
  CV_Assert(frame.depth() == CV_8U);
  const auto span = static_cast<int>(table_.size() - kChunk);
  const int values = frame.cols * frame.channels();
  cv::RNG rng = syn::make_rng(seed, syn::Stream::sensor_noise, frame_index);
  for (int y = 0; y < frame.rows; ++y) {
    std::uint8_t* row = frame.ptr<std::uint8_t>(y);
    for (int start = 0; start < values; start += kChunk) {
      const int count = std::min(kChunk, values - start);
      const std::int8_t* noise = table_.data() + rng.uniform(0, span);
      std::uint8_t* p = row + start;
      for (int i = 0; i < count; ++i) {
        const int v = p[i] + noise[i];
        p[i] = static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
      }
    }
  }
}

}  // namespace firetrack::sim::render
