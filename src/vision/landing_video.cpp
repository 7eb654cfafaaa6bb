#include "firetrack/vision/landing_video.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <stdexcept>

#include "landing_ridge.hpp"

namespace firetrack::vision {

namespace {

// The change image's histogram is taken over every kSampleStep-th pixel of
// every kSampleStep-th row: its median and MAD do not need every pixel.
constexpr int kSampleStep = 4;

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

// Beyond the trace's end, the water goes on through gaps the trace could
// not bridge (a jet breaks into droplets before it lands): along the end's
// direction, in a corridor that widens as it goes, while change pixels are
// there. Returns the last point with water; left_frame when the corridor
// reaches the frame's edge with water still in it.
cv::Point2d walk_beyond(const cv::Mat& change, double threshold, const cv::Point2d& end_px,
                        const cv::Point2d& direction, double half_width_px, double max_gap_px,
                        bool& left_frame) {
  left_frame = false;
  const cv::Point2d across{-direction.y, direction.x};
  cv::Point2d last_water = end_px;
  double gap_px = 0.0;
  const double limit_px = std::hypot(change.cols, change.rows);
  for (double s = 1.0; s < limit_px; s += 1.0) {
    const cv::Point2d centre = end_px + s * direction;
    if (centre.x < 0 || centre.y < 0 || centre.x > change.cols - 1 || centre.y > change.rows - 1) {
      left_frame = gap_px <= max_gap_px * 0.5;
      break;
    }
    const double half = half_width_px + 0.3 * s;
    bool water = false;
    for (double c = -half; c <= half && !water; c += 1.0) {
      const cv::Point p = centre + c * across;
      if (p.x < 0 || p.y < 0 || p.x >= change.cols || p.y >= change.rows) continue;
      water = change.at<uchar>(p) >= threshold;
    }
    if (water) {
      last_water = centre;
      gap_px = 0.0;
    } else if ((gap_px += 1.0) > max_gap_px) {
      break;
    }
  }
  return last_water;
}

// Distance from `point` to the segment from `from` to `to`.
double distance_to_segment(const cv::Point2d& point, const cv::Point2d& from,
                           const cv::Point2d& to) {
  const cv::Point2d along = to - from;
  const double length2 = along.dot(along);
  const double t = length2 > 0.0 ? std::clamp((point - from).dot(along) / length2, 0.0, 1.0) : 0.0;
  return cv::norm(point - (from + t * along));
}

// The splash in the change image, found apart from the trace: about the
// water's way from `from_px` to its far end `far_px`, the change pixels,
// droplets joined (a closing) and the stream and loose droplets removed (an
// opening wider than the stream: a splash is wide where the stream is
// narrow); of the blobs within radius_px of that way, the one nearest the
// far end, holes filled, and the change-weighted centroid of its part wide
// across the water's arrival `direction` (below). With from_px = far_px the
// way is the far end alone.
Splash find_splash(const cv::Mat& change, const cv::Mat& frame, double max_red_over_blue,
                   double threshold, const cv::Point2d& from_px, const cv::Point2d& far_px,
                   const cv::Point2d& direction, double radius_px, int opening_px, int min_pixels,
                   cv::Mat& mask, cv::Mat& fire_mask) {
  Splash splash;
  const int reach = static_cast<int>(std::ceil(2.0 * radius_px));
  const auto box_about = [&](const cv::Point2d& point) {
    return cv::Rect(static_cast<int>(point.x) - reach, static_cast<int>(point.y) - reach,
                    2 * reach + 1, 2 * reach + 1);
  };
  const cv::Rect around =
      (box_about(far_px) | box_about(from_px)) & cv::Rect(0, 0, change.cols, change.rows);
  if (around.empty()) return splash;
  const cv::Mat region = change(around);
  cv::threshold(region, mask, threshold - 1.0, 255, cv::THRESH_BINARY);
  if (frame.type() == CV_8UC3 && max_red_over_blue > 0.0) {
    // Flames flicker where the water lands: their change is not water.
    const cv::Mat colour = frame(around);
    fire_mask.create(colour.size(), CV_8UC1);
    for (int row = 0; row < colour.rows; ++row) {
      const cv::Vec3b* line = colour.ptr<cv::Vec3b>(row);
      uchar* out = fire_mask.ptr<uchar>(row);
      for (int col = 0; col < colour.cols; ++col) {
        out[col] = line[col][2] - line[col][0] > max_red_over_blue ? 0 : 255;
      }
    }
    cv::bitwise_and(mask, fire_mask, mask);
  }
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {opening_px, opening_px}));
  cv::Mat labels;
  const int count = cv::connectedComponents(mask, labels, 8, CV_32S);
  if (count < 2) return splash;
  const cv::Point2d far_in_region = far_px - cv::Point2d(around.x, around.y);
  const cv::Point2d from_in_region = from_px - cv::Point2d(around.x, around.y);
  std::vector<double> nearest(static_cast<std::size_t>(count), 1e18);
  std::vector<double> off_the_way(static_cast<std::size_t>(count), 1e18);
  for (int row = 0; row < labels.rows; ++row) {
    const int* line = labels.ptr<int>(row);
    for (int col = 0; col < labels.cols; ++col) {
      if (line[col] == 0) continue;
      const cv::Point2d pixel(col, row);
      const cv::Point2d offset = pixel - far_in_region;
      const auto label = static_cast<std::size_t>(line[col]);
      nearest[label] = std::min(nearest[label], offset.dot(offset));
      off_the_way[label] =
          std::min(off_the_way[label], distance_to_segment(pixel, from_in_region, far_in_region));
    }
  }
  int chosen = 0;
  for (int label = 1; label < count; ++label) {
    const auto k = static_cast<std::size_t>(label);
    if (off_the_way[k] > radius_px) continue;
    if (chosen == 0 || nearest[k] < nearest[static_cast<std::size_t>(chosen)]) chosen = label;
  }
  if (chosen == 0) return splash;
  // The blob's width across the water's direction, by 1 px steps along it.
  // The splash lies on the ground, symmetric about the landing, and is
  // widest across its middle; the water still in the air (the breaking jet,
  // its falling droplets, joined to the splash by the closing) comes into
  // it from upstream and is narrower. Seen from behind the nozzle that
  // water projects onto ground beyond the landing, so counting it in would
  // put the landing too far: where the blob is far away and only a few
  // pixels high, by metres. Only the steps at least kWideShare of the
  // widest count toward the centre.
  constexpr double kWideShare = 0.6;
  // Every pixel of the box lies within half_span of the far end along any
  // direction (the box's half diagonal, and the way's length), so each step
  // is its own: none gathers the pixels beyond the steps' ends, which would
  // make the stream's upstream part one "widest" step when the arrival is
  // diagonal.
  const int half_span =
      static_cast<int>(std::ceil(std::numbers::sqrt2 * (reach + 1) + cv::norm(far_px - from_px))) +
      1;
  const int steps = 2 * half_span + 1;
  const auto step_of = [&](int col, int row) {
    const double along = (cv::Point2d(col, row) - far_in_region).dot(direction);
    return std::clamp(static_cast<int>(std::lround(along)) + half_span, 0, steps - 1);
  };
  // The blob with its holes filled: a fire where the water lands is not
  // change (above), and leaves a hole in the splash's middle that would
  // make its widest steps the rim's.
  cv::Mat blob(labels.rows + 2, labels.cols + 2, CV_8UC1, cv::Scalar(0));
  cv::Mat blob_inside = blob(cv::Rect(1, 1, labels.cols, labels.rows));
  cv::compare(labels, chosen, blob_inside, cv::CMP_EQ);
  cv::Mat outside = blob.clone();
  cv::floodFill(outside, cv::Point(0, 0), cv::Scalar(255));
  cv::bitwise_or(blob_inside, ~outside(cv::Rect(1, 1, labels.cols, labels.rows)), blob_inside);
  std::vector<int> width(static_cast<std::size_t>(steps), 0);
  int pixels = 0;
  for (int row = 0; row < labels.rows; ++row) {
    const uchar* line = blob_inside.ptr<uchar>(row);
    for (int col = 0; col < labels.cols; ++col) {
      if (line[col] == 0) continue;
      ++width[static_cast<std::size_t>(step_of(col, row))];
      ++pixels;
    }
  }
  if (pixels < min_pixels) return splash;
  const int widest = *std::max_element(width.begin(), width.end());
  // Change-weighted, over the blob's own pixels (not its filled holes) in
  // the wide steps: the stream's narrow part is already left out by the
  // steps, and the splash's strong change counts for more than the faint
  // change about it. Unweighted, evaluate's reference p90 was 18.7 px
  // against 15.1 px weighted (40 frames, seed 3), with the far landings as
  // near (paper_45_45 0.25 m at the median either way).
  double sum_weight = 0.0;
  cv::Point2d sum{0, 0};
  for (int row = 0; row < labels.rows; ++row) {
    const int* own = labels.ptr<int>(row);
    const uchar* values = region.ptr<uchar>(row);
    for (int col = 0; col < labels.cols; ++col) {
      if (own[col] != chosen) continue;
      if (width[static_cast<std::size_t>(step_of(col, row))] < kWideShare * widest) continue;
      const double weight = std::max(1.0, values[col] - threshold + 1.0);
      sum += weight * cv::Point2d(col, row);
      sum_weight += weight;
    }
  }
  splash.found = true;
  splash.centre_px = sum / sum_weight + cv::Point2d(around.x, around.y);
  splash.radius_px = std::sqrt(pixels / std::numbers::pi);
  return splash;
}

// The water's direction as it arrives: the trace's chord from three splash
// radii back (or its start, if nearer) to one back. Not its end's own
// direction: within the splash the trace may turn along the splash's long
// axis (a far splash, seen nearly edge on, is several times wider than
// high), or around a fire in it.
cv::Point2d arrival_direction(const detail::RidgeTrace& trace, double radius_px) {
  std::optional<cv::Point2d> near_end;
  std::optional<cv::Point2d> far_back;
  for (auto point = trace.points.rbegin(); point != trace.points.rend(); ++point) {
    const double from_end = cv::norm(*point - trace.end_px);
    if (!near_end && from_end >= radius_px) near_end = *point;
    if (near_end) far_back = *point;
    if (from_end >= 3.0 * radius_px) break;
  }
  if (near_end && far_back) {
    const cv::Point2d chord = *near_end - *far_back;
    const double length = cv::norm(chord);
    if (length > 0.5 * radius_px) return chord / length;
  }
  return trace.end_direction;
}

double median_of(std::vector<double> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

cv::Rect landing_search_region(cv::Size frame_size, const cv::Point2d& nozzle_px,
                               const std::vector<cv::Point2d>& expected_landings_px,
                               double margin_share) {
  const cv::Rect whole({0, 0}, frame_size);
  if (expected_landings_px.empty()) return whole;
  const auto clamp_x = [&](double x) { return std::clamp(x, 0.0, frame_size.width - 1.0); };
  const auto clamp_y = [&](double y) { return std::clamp(y, 0.0, frame_size.height - 1.0); };
  double left = clamp_x(nozzle_px.x);
  double right = left;
  double top = clamp_y(nozzle_px.y);
  double bottom = top;
  for (const cv::Point2d& landing : expected_landings_px) {
    if (!std::isfinite(landing.x) || !std::isfinite(landing.y)) return whole;
    left = std::min(left, clamp_x(landing.x));
    right = std::max(right, clamp_x(landing.x));
    top = std::min(top, clamp_y(landing.y));
    bottom = std::max(bottom, clamp_y(landing.y));
  }
  const double margin = margin_share * frame_size.height;
  const auto low = [](double value) { return static_cast<int>(std::floor(value)); };
  const auto high = [](double value) { return static_cast<int>(std::ceil(value)); };
  return cv::Rect(cv::Point(low(left - margin), low(top - margin)),
                  cv::Point(high(right + margin) + 1, high(bottom + margin) + 1)) &
         whole;
}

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
  judge(frame, grey, reference_, cv::Mat(), nozzle_px_, cv::Rect({0, 0}, grey.size()), judged);
  update_window(judged, landing);
}

void VideoLandingDetector::process_against(const cv::Mat& frame, const cv::Mat& reference,
                                           const cv::Mat& uncovered, const cv::Point2d& nozzle_px,
                                           VideoLanding& landing, const cv::Rect& region) {
  landing = VideoLanding{};
  if (frame.type() != CV_8UC1 && frame.type() != CV_8UC3) {
    throw std::invalid_argument("a video frame must be 8-bit grey or BGR");
  }
  if (reference.type() != CV_8UC1 || reference.size() != frame.size()) {
    throw std::invalid_argument("the water-off reference must be 8-bit grey of the frame's size");
  }
  if (!uncovered.empty() && (uncovered.type() != CV_8UC1 || uncovered.size() != frame.size())) {
    throw std::invalid_argument("the reference's uncovered mask must be 8-bit of the frame's size");
  }
  const cv::Rect whole({0, 0}, frame.size());
  const cv::Rect judged_region = region.empty() ? whole : region & whole;
  // Grey only where it is judged: outside the region nothing is read.
  grey_.create(frame.size(), CV_8UC1);
  if (frame.type() == CV_8UC3) {
    cv::Mat grey_part = grey_(judged_region);
    cv::cvtColor(frame(judged_region), grey_part, cv::COLOR_BGR2GRAY);
  } else {
    frame(judged_region).copyTo(grey_(judged_region));
  }
  VideoLanding judged;
  judge(frame, grey_, reference, uncovered, nozzle_px, judged_region, judged);
  update_window(judged, landing);
}

void VideoLandingDetector::restart_window() {
  window_found_.clear();
  window_points_.clear();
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

void VideoLandingDetector::judge(const cv::Mat& frame, const cv::Mat& grey,
                                 const cv::Mat& reference, const cv::Mat& uncovered,
                                 const cv::Point2d& nozzle_px, const cv::Rect& region,
                                 VideoLanding& landing) {
  // Outside the region nothing is known to change.
  raw_change_.create(grey.size(), CV_8UC1);
  if (region.size() != grey.size()) raw_change_.setTo(0);
  cv::Mat raw_part = raw_change_(region);
  cv::absdiff(grey(region), reference(region), raw_part);
  // Where the (turned) reference does not see, nothing is known to change.
  if (!uncovered.empty()) raw_part.setTo(0, uncovered(region));
  // A 3x3 mean: the trace and the splash see water, not single noisy pixels.
  change_.create(grey.size(), CV_8UC1);
  if (region.size() != grey.size()) change_.setTo(0);
  cv::Mat change_part = change_(region);
  cv::blur(raw_part, change_part, {3, 3});
  const double scale = grey.rows / 720.0;
  detail::RidgeSettings settings;
  settings.side_offset_px = std::max(4.0, 16.0 * scale);
  settings.max_cross_shift_px = std::max(1.5, 3.0 * scale);
  settings.min_ridge_grey = params_.min_change_grey;
  settings.max_gap_px = std::max(8.0, 32.0 * scale);
  settings.start_radius_px = std::max(3.0, 10.0 * scale);
  settings.probe_length_px = std::max(24.0, 100.0 * scale);
  settings.min_length_px = 0.05 * std::hypot(grey.cols, grey.rows);
  detail::RidgeTrace trace;  // offline: allocation is no concern here
  detail::trace_ridge(change_, nozzle_px, settings, trace);
  if (!trace.found) return;
  landing.jet_found = true;
  landing.points = trace.points;
  if (trace.left_frame) {
    landing.landing_out_of_view = true;
    landing.exit_px = trace.end_px;
    return;
  }
  const double threshold =
      change_threshold(change_part, params_.change_sigmas, params_.min_splash_change_grey);
  const double radius_px = std::max(6.0, params_.splash_radius_px_at_720p * scale);
  bool left_frame = false;
  const cv::Point2d far_px = walk_beyond(change_, threshold, trace.end_px, trace.end_direction,
                                         settings.side_offset_px, settings.max_gap_px, left_frame);
  if (left_frame) {
    landing.landing_out_of_view = true;
    landing.exit_px = far_px;
    return;
  }
  // Wider than any stream at this scale (jets are 4 to 14 px wide at 720 rows).
  const int opening_px = std::max(5, static_cast<int>(std::lround(20.0 * scale))) | 1;
  const cv::Point2d arrival = arrival_direction(trace, radius_px);
  Splash splash =
      find_splash(change_, frame, params_.max_red_over_blue, threshold, far_px, far_px, arrival,
                  radius_px, opening_px, params_.min_splash_pixels, splash_mask_, fire_mask_);
  if (!splash.found && cv::norm(far_px - trace.end_px) > radius_px) {
    // The walk beyond the trace's end goes on while any pixel across its
    // widening corridor is change: a few stray ones (the sensor's noise, an
    // edge the reference does not quite match) carry it past the splash,
    // which then lies farther than radius_px from where the walk stopped.
    // The splash is then looked for along the whole way walked.
    splash = find_splash(change_, frame, params_.max_red_over_blue, threshold, trace.end_px, far_px,
                         arrival, radius_px, opening_px, params_.min_splash_pixels, splash_mask_,
                         fire_mask_);
  }
  if (params_.require_splash && !splash.found) return;
  landing.splash_found = splash.found;
  landing.landing_in_view = true;
  landing.landing_px = splash.found ? splash.centre_px : far_px;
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
