#include "firetrack/vision/frame_quality.hpp"

#include <algorithm>
#include <cstdlib>

namespace firetrack::vision {

std::string_view describe(FrameVerdict verdict) {
  switch (verdict) {
    case FrameVerdict::usable:
      return "usable";
    case FrameVerdict::invalid:
      return "not an 8-bit grey or BGR image";
    case FrameVerdict::corrupted:
      return "corrupted: part of the frame is missing";
    case FrameVerdict::saturated:
      return "saturated: the camera is blinded";
    case FrameVerdict::under_exposed:
      return "under-exposed: nothing shows above the noise";
  }
  return "unknown verdict";
}

bool is_supported_frame(const cv::Mat& frame) {
  return !frame.empty() && frame.dims == 2 && (frame.type() == CV_8UC1 || frame.type() == CV_8UC3);
}

void compute_grey_statistics(const cv::Mat& grey, GreyStatistics& statistics) {
  CV_Assert(grey.type() == CV_8UC1);
  statistics.histogram.fill(0);
  int constant_rows = 0;
  for (int row = 0; row < grey.rows; ++row) {
    const std::uint8_t* pixels = grey.ptr<std::uint8_t>(row);
    const std::uint8_t first = pixels[0];
    bool constant = true;
    for (int column = 0; column < grey.cols; ++column) {
      ++statistics.histogram[pixels[column]];
      constant = constant && pixels[column] == first;
    }
    // A row pinned at 0 or 255 is clipping (a black or blinded sensor), which
    // the exposure checks judge; a torn frame's filler is a mid grey.
    constant_rows += constant && first != 0 && first != 255 ? 1 : 0;
  }
  statistics.pixel_count = static_cast<std::uint32_t>(grey.total());
  statistics.constant_row_fraction =
      grey.rows > 0 ? static_cast<double>(constant_rows) / grey.rows : 0.0;

  const auto& histogram = statistics.histogram;
  const double half = 0.5 * statistics.pixel_count;
  const double limit_999 = 0.999 * statistics.pixel_count;
  std::uint64_t cumulative = 0;
  int median = -1;
  statistics.percentile_999 = 255;
  bool percentile_found = false;
  for (int level = 0; level < 256; ++level) {
    cumulative += histogram[level];
    if (median < 0 && cumulative >= half) median = level;
    if (!percentile_found && cumulative >= limit_999) {
      statistics.percentile_999 = level;
      percentile_found = true;
    }
  }
  statistics.median = median < 0 ? 0.0 : median;

  // The median absolute deviation, from the same histogram.
  std::array<std::uint32_t, 256> deviations{};
  for (int level = 0; level < 256; ++level) {
    deviations[static_cast<std::size_t>(std::abs(level - median))] += histogram[level];
  }
  cumulative = 0;
  int mad = 0;
  for (int deviation = 0; deviation < 256; ++deviation) {
    cumulative += deviations[deviation];
    if (cumulative >= half) {
      mad = deviation;
      break;
    }
  }
  // An 8-bit histogram quantises the MAD; half a level keeps a clean
  // synthetic frame from getting a zero sigma.
  statistics.robust_sigma = 1.4826 * std::max(0.5, static_cast<double>(mad));
}

FrameVerdict judge_frame(const GreyStatistics& statistics, const FrameQualityLimits& limits) {
  if (statistics.pixel_count == 0) return FrameVerdict::invalid;
  if (statistics.constant_row_fraction > limits.max_constant_row_fraction) {
    return FrameVerdict::corrupted;
  }
  std::uint64_t saturated = 0;
  for (int level = limits.saturation_level; level < 256; ++level)
    saturated += statistics.histogram[level];
  const double saturated_fraction = static_cast<double>(saturated) / statistics.pixel_count;
  if (saturated_fraction > limits.max_saturated_fraction) return FrameVerdict::saturated;
  if (statistics.percentile_999 < limits.min_percentile_999) return FrameVerdict::under_exposed;
  return FrameVerdict::usable;
}

}  // namespace firetrack::vision
