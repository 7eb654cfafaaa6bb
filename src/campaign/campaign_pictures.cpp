#include "firetrack/campaign/campaign_pictures.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>
#include <utility>

#include "firetrack/common/statistics.hpp"

namespace firetrack::campaign {
namespace {

constexpr int kWidthPx = 900;
constexpr int kHeightPx = 520;
constexpr int kLeftPx = 70;
constexpr int kRightPx = 70;
constexpr int kTopPx = 50;
constexpr int kBottomPx = 70;
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kBar(180, 120, 40);
const cv::Scalar kCumulative(40, 40, 200);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

std::string number_text(double value) {
  std::ostringstream text;
  text << std::setprecision(3) << value;
  return text.str();
}

void label(cv::Mat& picture, const std::string& text, cv::Point at, double scale = 0.45) {
  cv::putText(picture, text, at, kFont, scale, kInk, 1, cv::LINE_AA);
}

}  // namespace

double round_bin_width(const std::vector<double>& values, std::size_t bins) {
  const double largest = values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
  const double raw = std::max(largest, 1e-6) / static_cast<double>(std::max<std::size_t>(bins, 1));
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double step : {1.0, 2.0, 5.0}) {
    if (step * decade >= raw) return step * decade;
  }
  return 10.0 * decade;
}

std::vector<std::size_t> histogram_bins(const std::vector<double>& values, double bin_width) {
  const double largest = values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
  const auto count = static_cast<std::size_t>(std::floor(std::max(largest, 0.0) / bin_width)) + 1;
  std::vector<std::size_t> bins(count, 0);
  for (const double value : values) {
    const auto bin = static_cast<std::size_t>(std::floor(std::max(value, 0.0) / bin_width));
    ++bins[std::min(bin, count - 1)];
  }
  return bins;
}

cv::Mat histogram_picture(const std::vector<double>& values, const HistogramStyle& style) {
  cv::Mat picture(kHeightPx, kWidthPx, CV_8UC3, kWhite);
  const std::vector<std::size_t> bins = histogram_bins(values, style.bin_width);
  const std::size_t tallest = std::max<std::size_t>(*std::max_element(bins.begin(), bins.end()), 1);
  const int plot_width = kWidthPx - kLeftPx - kRightPx;
  const int plot_height = kHeightPx - kTopPx - kBottomPx;
  const int bottom = kTopPx + plot_height;
  const double bin_px = static_cast<double>(plot_width) / static_cast<double>(bins.size());
  const double span = style.bin_width * static_cast<double>(bins.size());  // the x axis's

  label(picture, style.title + "  (" + std::to_string(values.size()) + " trials)",
        {kLeftPx, kTopPx - 20}, 0.6);
  for (std::size_t k = 0; k < bins.size(); ++k) {
    const int height = static_cast<int>(
        std::lround(static_cast<double>(bins[k]) / static_cast<double>(tallest) * plot_height));
    const int left = kLeftPx + static_cast<int>(std::lround(static_cast<double>(k) * bin_px));
    const int right = kLeftPx + static_cast<int>(std::lround(static_cast<double>(k + 1) * bin_px));
    if (height > 0) {
      cv::rectangle(picture, cv::Point(left + 1, bottom - height), cv::Point(right - 1, bottom),
                    kBar, cv::FILLED);
    }
  }
  if (style.cumulative && !values.empty()) {
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    std::vector<cv::Point> steps;
    for (std::size_t i = 0; i < sorted.size(); ++i) {
      const int x = kLeftPx + static_cast<int>(std::lround(sorted[i] / span * plot_width));
      const double share = static_cast<double>(i + 1) / static_cast<double>(sorted.size());
      const int y = bottom - static_cast<int>(std::lround(share * plot_height));
      if (!steps.empty()) steps.emplace_back(x, steps.back().y);
      steps.emplace_back(x, y);
    }
    cv::polylines(picture, steps, false, kCumulative, 2, cv::LINE_AA);
    for (const int percent : {0, 50, 90, 100}) {
      const int y = bottom - percent * plot_height / 100;
      label(picture, std::to_string(percent) + " %", {kWidthPx - kRightPx + 8, y + 5});
    }
  }
  // The median and the 90th percentile, where the figures are read.
  int label_row = kTopPx + 14;
  for (const auto& [name, share] : {std::pair{"median", 0.5}, std::pair{"p90", 0.9}}) {
    const std::optional<double> at = percentile(values, share);
    if (!at) continue;
    const int x = kLeftPx + static_cast<int>(std::lround(*at / span * plot_width));
    for (int y = kTopPx; y < bottom; y += 8) {
      cv::line(picture, {x, y}, {x, std::min(y + 4, bottom)}, kInk, 1);
    }
    label(picture, std::string(name) + " " + number_text(*at), {x + 4, label_row});
    label_row += 16;
  }
  // Axes, ticks and labels.
  cv::line(picture, {kLeftPx, bottom}, {kWidthPx - kRightPx, bottom}, kInk, 1);
  cv::line(picture, {kLeftPx, kTopPx}, {kLeftPx, bottom}, kInk, 1);
  const std::size_t tick_every = std::max<std::size_t>(1, bins.size() / 10);
  for (std::size_t k = 0; k <= bins.size(); k += tick_every) {
    const int x = kLeftPx + static_cast<int>(std::lround(static_cast<double>(k) * bin_px));
    cv::line(picture, {x, bottom}, {x, bottom + 5}, kInk, 1);
    label(picture, number_text(static_cast<double>(k) * style.bin_width), {x - 10, bottom + 22});
  }
  for (const double share : {0.0, 0.5, 1.0}) {
    const int y = bottom - static_cast<int>(std::lround(share * plot_height));
    label(picture, number_text(share * static_cast<double>(tallest)), {kLeftPx - 40, y + 5});
  }
  label(picture, style.x_label, {kLeftPx + plot_width / 2 - 60, kHeightPx - 20}, 0.5);
  label(picture, "trials", {8, kTopPx - 20}, 0.45);
  return picture;
}

bool write_histogram(const std::filesystem::path& path, const std::vector<double>& values,
                     const HistogramStyle& style) {
  try {
    return cv::imwrite(path.string(), histogram_picture(values, style));
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace firetrack::campaign
