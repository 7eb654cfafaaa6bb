// Seeded random streams and noise fields for the synthetic frames.

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "firetrack/synthetic/drawing.hpp"

namespace firetrack::synthetic::drawing {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

constexpr std::size_t kTableSize = std::size_t{1} << 20U;

}  // namespace

cv::RNG make_rng(std::uint64_t seed, Stream stream, std::uint64_t a, std::uint64_t b) {
  std::uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ static_cast<std::uint64_t>(stream));
  h = splitmix64(h ^ a);
  h = splitmix64(h ^ b);
  // cv::RNG treats a zero state as "use the default"; avoid it.
  return cv::RNG(h == 0 ? 0x2545F4914F6CDD1DULL : h);
}

const std::vector<float>& unit_normal_table() {
  static const std::vector<float> table = [] {
    std::vector<float> values(kTableSize);
    cv::Mat view(1, static_cast<int>(values.size()), CV_32F, values.data());
    cv::RNG rng(0x5EEDF00DULL);
    rng.fill(view, cv::RNG::NORMAL, 0.0, 1.0);
    return values;
  }();
  return table;
}

cv::Mat grain_noise(cv::Size size, cv::RNG& rng) {
  const auto& table = unit_normal_table();
  constexpr int kChunk = 4096;  // values copied from one window of the table
  const auto span = static_cast<int>(table.size() - kChunk);
  cv::Mat out(size, CV_32F);
  for (int y = 0; y < size.height; ++y) {
    auto* dst = out.ptr<float>(y);
    for (int start = 0; start < size.width; start += kChunk) {
      const int count = std::min(kChunk, size.width - start);
      const float* src = table.data() + rng.uniform(0, span);
      std::copy(src, src + count, dst + start);
    }
  }
  return out;
}

cv::Mat smooth_noise(cv::Size size, double cell_px, cv::RNG& rng) {
  const double cell = std::max(cell_px, 1.0);
  const int cols = static_cast<int>(std::ceil(size.width / cell)) + 2;
  const int rows = static_cast<int>(std::ceil(size.height / cell)) + 2;
  cv::Mat coarse(rows, cols, CV_32F);
  rng.fill(coarse, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat fine;
  cv::resize(coarse, fine, cv::Size(static_cast<int>(cols * cell), static_cast<int>(rows * cell)),
             0.0, 0.0, cv::INTER_CUBIC);
  // Crop away the outer half cell, where the interpolation is clamped.
  const int margin = static_cast<int>(cell / 2.0);
  cv::Mat out = fine(cv::Rect(margin, margin, size.width, size.height)).clone();
  // Cubic interpolation of independent samples has a standard deviation of
  // about 0.75; scale back to about 1.
  out *= 1.0 / 0.75;
  return out;
}

}  // namespace firetrack::synthetic::drawing
