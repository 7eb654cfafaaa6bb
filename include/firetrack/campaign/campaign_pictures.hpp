#pragma once
// Pictures of a campaign for a person: a histogram of the trials' final
// landing errors and the distribution of their time from alarm to water on
// target, drawn with OpenCV.

#include <cstddef>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace firetrack::campaign {

// Counts of `values` in bins of `bin_width` from 0: bin k holds [k w,
// (k + 1) w); as many bins as the largest value needs, at least one.
std::vector<std::size_t> histogram_bins(const std::vector<double>& values, double bin_width);

// A round bin width (1, 2 or 5 times a power of ten) giving about
// `bins` bins up to the largest value.
double round_bin_width(const std::vector<double>& values, std::size_t bins);

struct HistogramStyle {
  std::string title;
  std::string x_label;  // with its unit
  double bin_width = 1.0;
  // Also draw the share of trials at or below each value (0 to 100 % on
  // the right), for a time whose percentiles matter.
  bool cumulative = false;
};

cv::Mat histogram_picture(const std::vector<double>& values, const HistogramStyle& style);

// Writes the picture to `path` (PNG); false where it could not.
bool write_histogram(const std::filesystem::path& path, const std::vector<double>& values,
                     const HistogramStyle& style);

}  // namespace firetrack::campaign
