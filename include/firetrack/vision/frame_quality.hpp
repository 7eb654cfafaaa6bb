#pragma once
// Whether a frame can be judged at all. A blinded, black or torn frame is
// reported as such: "no fire seen" would be a lie about a frame that could
// not have shown one.

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string_view>

namespace firetrack::vision {

enum class FrameVerdict {
  usable,
  invalid,        // empty, or not an 8-bit grey or BGR image
  corrupted,      // torn or partly missing: many constant rows
  saturated,      // camera blinded: a large share of the image at full scale
  under_exposed,  // nothing above the noise floor: not even a flame would show
};

std::string_view describe(FrameVerdict verdict);

// Statistics of a grey frame from its histogram, computed once and shared by
// the quality check and the detectors' adaptive thresholds.
struct GreyStatistics {
  std::array<std::uint32_t, 256> histogram{};
  std::uint32_t pixel_count = 0;
  double median = 0.0;
  // Median absolute deviation scaled to a Gaussian's sigma (1.4826 MAD).
  double robust_sigma = 0.0;
  int percentile_999 = 0;  // grey level below which 99.9% of pixels lie
  double constant_row_fraction = 0.0;
};

struct FrameQualityLimits {
  int saturation_level = 250;
  double max_saturated_fraction = 0.30;
  // Under-exposed when the 99.9th percentile stays below this grey level.
  int min_percentile_999 = 12;
  // Corrupted when more than this share of rows is perfectly constant at a
  // level other than 0 or 255 (a torn frame's missing part); real rows
  // always carry sensor noise.
  double max_constant_row_fraction = 0.20;
};

// Fills `statistics` from a single-channel 8-bit image (usually the
// detector's reduced working copy).
void compute_grey_statistics(const cv::Mat& grey, GreyStatistics& statistics);

FrameVerdict judge_frame(const GreyStatistics& statistics, const FrameQualityLimits& limits);

// True for the frame types the detectors accept: CV_8UC1 or CV_8UC3 (BGR),
// non-empty.
bool is_supported_frame(const cv::Mat& frame);

}  // namespace firetrack::vision
