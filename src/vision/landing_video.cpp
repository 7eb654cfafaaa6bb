#include "firetrack/vision/landing_video.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "landing_ridge.hpp"

namespace firetrack::vision {

namespace {

// The change image's histogram is taken over every kSampleStep-th pixel of
// every kSampleStep-th row: its median and MAD do not need every pixel.
constexpr int kSampleStep = 4;
constexpr int kSplashIterations = 4;

cv::Mat to_grey(const cv::Mat& frame, cv::Mat& buffer) {
  if (frame.type() == CV_8UC1) return frame;
  if (frame.type() != CV_8UC3) {
    throw std::invalid_argument("a video frame must be 8-bit grey or BGR");
  }
  cv::cvtColor(frame, buffer, cv::COLOR_BGR2GRAY);
  return buffer;
}

// The level a pixel of the change image must reach to be change: its
// median + sigmas robust sigmas, at least floor_grey.
double change_threshold(const cv::Mat& change, double sigmas, double floor_grey) {
  std::array<int, 256> histogram{};
  int count = 0;
  for (int row = 0; row < change.rows; row += kSampleStep) {
    const uchar* line = change.ptr<uchar>(row);
    for (int col = 0; col < change.cols; col += kSampleStep) {
      ++histogram[line[col]];
      ++count;
    }
  }
  const auto quantile = [&](const std::array<int, 256>& counts, double share) {
    int seen = 0;
    for (int level = 0; level < 256; ++level) {
      seen += counts[static_cast<std::size_t>(level)];
      if (seen >= share * count) return level;
    }
    return 255;
  };
  const int median = quantile(histogram, 0.5);
  std::array<int, 256> deviations{};
  for (int level = 0; level < 256; ++level) {
    deviations[static_cast<std::size_t>(std::abs(level - median))] +=
        histogram[static_cast<std::size_t>(level)];
  }
  const double sigma = 1.4826 * quantile(deviations, 0.5);
  return std::max(floor_grey, median + sigmas * sigma);
}

struct Splash {
  bool found = false;
  cv::Point2d centre_px;
  double radius_px = 0.0;
};

// The splash in the change image, found apart from the trace: the
// change-weighted centroid of the change pixels within radius_px of a seed
// beyond the trace's end (the trace stops where the water widens, or at a
// gap), recentred a few times. The arriving stream (behind the trace's end,
// within stream_half_width_px of its direction) is left out.
Splash find_splash(const cv::Mat& change, double threshold, const cv::Point2d& end_px,
                   const cv::Point2d& direction, double radius_px, double stream_half_width_px,
                   int min_pixels) {
  Splash splash;
  cv::Point2d centre = end_px + 0.5 * radius_px * direction;
  int pixels = 0;
  for (int iteration = 0; iteration < kSplashIterations; ++iteration) {
    const int col0 = std::max(0, static_cast<int>(std::floor(centre.x - radius_px)));
    const int col1 = std::min(change.cols - 1, static_cast<int>(std::ceil(centre.x + radius_px)));
    const int row0 = std::max(0, static_cast<int>(std::floor(centre.y - radius_px)));
    const int row1 = std::min(change.rows - 1, static_cast<int>(std::ceil(centre.y + radius_px)));
    double sum_weight = 0.0;
    cv::Point2d sum{0, 0};
    pixels = 0;
    for (int row = row0; row <= row1; ++row) {
      const uchar* line = change.ptr<uchar>(row);
      for (int col = col0; col <= col1; ++col) {
        const double value = line[col];
        if (value < threshold) continue;
        const cv::Point2d p{static_cast<double>(col), static_cast<double>(row)};
        const cv::Point2d from_centre = p - centre;
        if (from_centre.dot(from_centre) > radius_px * radius_px) continue;
        const cv::Point2d from_end = p - end_px;
        const double along = from_end.dot(direction);
        const double across = std::abs(from_end.x * direction.y - from_end.y * direction.x);
        if (along < 0.0 && across < stream_half_width_px) continue;
        const double weight = value - threshold + 1.0;
        sum += weight * p;
        sum_weight += weight;
        ++pixels;
      }
    }
    if (pixels < min_pixels) return splash;
    centre = sum / sum_weight;
  }
  splash.found = true;
  splash.centre_px = centre;
  splash.radius_px = std::sqrt(pixels / std::numbers::pi);
  return splash;
}

double median_of(std::vector<double> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

VideoLandingDetector::VideoLandingDetector(const VideoLandingParams& params,
                                           const cv::Point2d& nozzle_px)
    : params_(params), nozzle_px_(nozzle_px) {
  params_.reference_frames = std::max(1, params_.reference_frames);
  params_.window_frames = std::max(1, params_.window_frames);
  params_.min_splash_pixels = std::max(1, params_.min_splash_pixels);
}

void VideoLandingDetector::process(const cv::Mat& frame, VideoLanding& landing) {
  landing = VideoLanding{};
  const cv::Mat grey = to_grey(frame, grey_);
  const cv::Size size =
      reference_.empty()
          ? (reference_frames_.empty() ? grey.size() : reference_frames_.front().size())
          : reference_.size();
  if (grey.size() != size) throw std::invalid_argument("the video's frames change size");
  if (reference_.empty()) {
    reference_frames_.push_back(grey.clone());
    landing.reference = true;
    if (static_cast<int>(reference_frames_.size()) == params_.reference_frames) build_reference();
    return;
  }
  VideoLanding judged;
  judge(grey, judged);
  update_window(judged, landing);
}

void VideoLandingDetector::build_reference() {
  // The per-pixel median: a bird or a leaf crossing one frame stays out.
  const cv::Size size = reference_frames_.front().size();
  reference_.create(size, CV_8UC1);
  std::vector<uchar> values(reference_frames_.size());
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  for (int row = 0; row < size.height; ++row) {
    uchar* out = reference_.ptr<uchar>(row);
    for (int col = 0; col < size.width; ++col) {
      for (std::size_t k = 0; k < reference_frames_.size(); ++k) {
        values[k] = reference_frames_[k].ptr<uchar>(row)[col];
      }
      std::nth_element(values.begin(), middle, values.end());
      out[col] = *middle;
    }
  }
  reference_frames_.clear();
}

void VideoLandingDetector::judge(const cv::Mat& grey, VideoLanding& landing) {
  cv::absdiff(grey, reference_, change_);
  // A 3x3 mean: the trace and the splash see water, not single noisy pixels.
  cv::blur(change_, change_, {3, 3});
  const double scale = grey.rows / 720.0;
  detail::RidgeSettings settings;
  settings.side_offset_px = std::max(4.0, 16.0 * scale);
  settings.max_cross_shift_px = std::max(1.5, 3.0 * scale);
  settings.min_ridge_grey = params_.min_change_grey;
  settings.max_gap_px = std::max(8.0, 32.0 * scale);
  settings.start_radius_px = std::max(3.0, 10.0 * scale);
  settings.probe_length_px = std::max(24.0, 100.0 * scale);
  settings.min_length_px = 0.05 * std::hypot(grey.cols, grey.rows);
  detail::RidgeTrace trace;
  detail::trace_ridge(change_, nozzle_px_, settings, trace);
  if (!trace.found) return;
  landing.jet_found = true;
  landing.points = trace.points;
  if (trace.left_frame) {
    landing.landing_out_of_view = true;
    landing.exit_px = trace.end_px;
    return;
  }
  const double threshold =
      change_threshold(change_, params_.change_sigmas, params_.min_splash_change_grey);
  const double radius_px = std::max(6.0, params_.splash_radius_px_at_720p * scale);
  const Splash splash = find_splash(change_, threshold, trace.end_px, trace.end_direction,
                                    radius_px, settings.side_offset_px, params_.min_splash_pixels);
  landing.landing_in_view = true;
  landing.landing_px = splash.found ? splash.centre_px : trace.end_px;
  landing.splash_radius_px = splash.radius_px;
}

void VideoLandingDetector::update_window(const VideoLanding& judged, VideoLanding& out) {
  out = judged;
  window_found_.push_back(judged.landing_in_view);
  window_points_.push_back(judged.landing_px);
  while (static_cast<int>(window_found_.size()) > params_.window_frames) {
    window_found_.pop_front();
    window_points_.pop_front();
  }
  std::vector<double> us;
  std::vector<double> vs;
  for (std::size_t k = 0; k < window_found_.size(); ++k) {
    if (!window_found_[k]) continue;
    us.push_back(window_points_[k].x);
    vs.push_back(window_points_[k].y);
  }
  out.window_landings = static_cast<int>(us.size());
  if (us.empty()) return;
  out.window_found = true;
  out.window_landing_px = {median_of(us), median_of(vs)};
  std::vector<double> distances;
  for (std::size_t k = 0; k < us.size(); ++k) {
    distances.push_back(
        std::hypot(us[k] - out.window_landing_px.x, vs[k] - out.window_landing_px.y));
  }
  out.window_spread_px = median_of(distances);
}

}  // namespace firetrack::vision
