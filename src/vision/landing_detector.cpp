#include "firetrack/vision/landing_detector.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "grey_frames.hpp"
#include "landing_path.hpp"
#include "landing_splash.hpp"

namespace firetrack::vision {

namespace {

// Splash candidates looked at along the walk, nozzle side first.
constexpr std::size_t kMaxSplashCandidates = 4;
// A splash candidate: water at least this many jet widths wide across the
// walk's corridor (less than the splash check's splash_width_factor: the
// corridor cuts a small splash's chords).
constexpr double kCandidateWidthFactor = 1.35;
// The splash's centre may lie off the predicted path by the jet's width
// plus this share of its radius.
constexpr double kOffsetRadiusShare = 0.15;
// The refinement's last move, at most.
constexpr double kMaxLastShiftPx = 1.0;
// Beyond a splash (from this many radii past its centre, over a walk gap)
// at most this share of the walk's steps may hold water: more is the jet
// going on past whatever was taken for a splash, or something bright there.
constexpr double kBeyondRadii = 1.3;
constexpr double kMaxWaterBeyond = 0.2;

// Image coordinates of a trace position given as (scan, cross).
cv::Point to_image(bool by_rows, int scan, int cross) {
  return by_rows ? cv::Point(cross, scan) : cv::Point(scan, cross);
}

// Mean colour over `along` pixels along the scan and 3 across, clipped to
// the image.
PatchColour patch_colour(const cv::Mat& frame, bool by_rows, int scan, int cross, int along) {
  const int half_along = along / 2;
  double sums[3] = {0.0, 0.0, 0.0};
  double count = 0.0;
  for (int a = -half_along; a <= half_along; ++a) {
    for (int c = -1; c <= 1; ++c) {
      const cv::Point point = to_image(by_rows, scan + a, cross + c);
      if (point.x < 0 || point.y < 0 || point.x >= frame.cols || point.y >= frame.rows) continue;
      if (frame.channels() == 3) {
        const cv::Vec3b& pixel = frame.at<cv::Vec3b>(point);
        sums[0] += pixel[0];
        sums[1] += pixel[1];
        sums[2] += pixel[2];
      } else {
        const double grey = frame.at<std::uint8_t>(point);
        sums[0] += grey;
        sums[1] += grey;
        sums[2] += grey;
      }
      count += 1.0;
    }
  }
  PatchColour colour;
  if (count == 0.0) return colour;
  colour.blue = sums[0] / count;
  colour.green = sums[1] / count;
  colour.red = sums[2] / count;
  // Eq 10.
  colour.grey = 0.114 * colour.blue + 0.587 * colour.green + 0.299 * colour.red;
  return colour;
}

// Eq 11: the chromatic aberration between two points.
double chromatic_aberration(const PatchColour& m, const PatchColour& n) {
  return std::abs(m.red - n.red) + std::abs(m.green - n.green) + std::abs(m.blue - n.blue);
}

}  // namespace

LandingPointDetector::LandingPointDetector(const LandingDetectorParams& params) : params_(params) {
  params_.reduction = std::clamp(params_.reduction, 1, 4);
  params_.along_average_px = std::max(1, params_.along_average_px | 1);
  params_.end_test_step = std::max(1, params_.end_test_step);
  params_.end_confirm_steps = std::max(1, params_.end_confirm_steps);
  // Below 0.5 a splash that fails a check would be reported.
  params_.min_confidence = std::clamp(params_.min_confidence, 0.5, 1.0);
  params_.max_splash_radius_px_at_720p = std::max(1.0, params_.max_splash_radius_px_at_720p);
}

void LandingPointDetector::detect(const cv::Mat& frame, const cv::Point2d& nozzle_px,
                                  JetDetection& detection) {
  detection.found = false;
  detection.points.clear();
  detection.confidence = 0.0;
  detection.splash_radius_px = 0.0;
  detection.status = LandingStatus::no_jet;
  if (!is_supported_frame(frame)) {
    detection.verdict = FrameVerdict::invalid;
    return;
  }
  const GreyFrames frames = make_grey_frames(frame, params_.reduction, grey_, reduced_);
  const cv::Mat* grey = frames.full;
  const double scale = frames.scale;
  compute_grey_statistics(reduced_, statistics_);
  detection.verdict = judge_frame(statistics_, params_.quality);
  if (detection.verdict != FrameVerdict::usable) return;

  // Binarisation. Impurity points are left to the region filters below:
  // a morphological opening would also erase a thin jet (4 px at full
  // resolution is 2 px here).
  const double threshold =
      statistics_.median +
      std::max(params_.min_contrast_grey, params_.threshold_sigmas * statistics_.robust_sigma);
  cv::threshold(reduced_, binary_, std::min(threshold, 254.0), 255, cv::THRESH_BINARY);
  const int label_count = cv::connectedComponentsWithStats(binary_, labels_, stats_, centroids_, 8,
                                                           CV_32S, cv::CCL_GRANA);

  // Rejection of disturbing regions: the jet starts at the nozzle, is long
  // and elongated; a fire or a sunlit puddle is not.
  const double diagonal_px = std::hypot(frame.cols, frame.rows);
  const cv::Point2d nozzle_reduced = nozzle_px * (1.0 / scale);
  int jet_label = -1;
  double jet_area = 0.0;
  for (int label = 1; label < label_count; ++label) {
    const cv::Rect box(
        stats_.at<int>(label, cv::CC_STAT_LEFT), stats_.at<int>(label, cv::CC_STAT_TOP),
        stats_.at<int>(label, cv::CC_STAT_WIDTH), stats_.at<int>(label, cv::CC_STAT_HEIGHT));
    const double area = stats_.at<int>(label, cv::CC_STAT_AREA);
    const double gap_x = std::max({box.x - nozzle_reduced.x, 0.0, nozzle_reduced.x - box.br().x});
    const double gap_y = std::max({box.y - nozzle_reduced.y, 0.0, nozzle_reduced.y - box.br().y});
    if (std::hypot(gap_x, gap_y) * scale > params_.nozzle_search_fraction * diagonal_px) continue;
    // Length: from the nozzle to the farthest corner of the region's box.
    double length = 0.0;
    for (const cv::Point2d corner :
         {cv::Point2d(box.x, box.y), cv::Point2d(box.br().x, box.y), cv::Point2d(box.x, box.br().y),
          cv::Point2d(box.br().x, box.br().y)}) {
      length = std::max(length, cv::norm(corner - nozzle_reduced));
    }
    if (length * scale < params_.min_length_fraction * diagonal_px) continue;
    if (length * length / area < params_.min_elongation) continue;
    if (area > jet_area) {
      jet_area = area;
      jet_label = label;
    }
  }
  if (jet_label < 0) return;

  // The main direction, nozzle to the region's centroid: rows where the jet
  // runs closer to vertical, columns otherwise.
  const cv::Point2d centroid(centroids_.at<double>(jet_label, 0) * scale,
                             centroids_.at<double>(jet_label, 1) * scale);
  const cv::Point2d direction = centroid - nozzle_px;
  const bool by_rows = std::abs(direction.y) >= std::abs(direction.x);
  const int step = (by_rows ? direction.y : direction.x) >= 0.0 ? 1 : -1;
  const int scan_size = by_rows ? frame.rows : frame.cols;
  const int cross_size = by_rows ? frame.cols : frame.rows;
  detection.scanned_by_rows = by_rows;

  const double rows_scale = frame.rows / 720.0;
  const int half_window =
      std::max(2, static_cast<int>(std::lround(params_.window_half_width_px_at_720p * rows_scale)));
  const int band_half_width =
      std::max(half_window + 2,
               static_cast<int>(std::lround(params_.band_half_width_fraction * diagonal_px)));
  const int max_gap_steps =
      std::max(3, static_cast<int>(std::lround(params_.max_gap_fraction * scan_size)));
  const int along = params_.along_average_px;
  const int half_along = along / 2;
  int scan = std::clamp(static_cast<int>(std::lround(by_rows ? nozzle_px.y : nozzle_px.x)), 0,
                        scan_size - 1);
  double cross = std::clamp(by_rows ? nozzle_px.x : nozzle_px.y, 0.0, cross_size - 1.0);

  std::vector<PatchColour>& colours = trace_colours_;
  colours.clear();
  // Capacity for the longest trace and widest band this frame size allows,
  // so that a later, longer trace does not grow them.
  const auto capacity = static_cast<std::size_t>(std::max(scan_size, 2 * band_half_width + 1));
  for (std::vector<double>* buffer :
       {&water_width_px_, &jet_peak_grey_, &water_ground_, &band_values_, &band_sorted_}) {
    buffer->reserve(capacity);
  }
  trace_colours_.reserve(capacity);
  // The walk is at most a diagonal long; the trace's points are followed
  // by the path every 4 px.
  const auto walk_capacity = static_cast<std::size_t>(diagonal_px) + 2;
  detection.points.reserve(capacity + walk_capacity / 4 + 1);
  walk_.offset.reserve(walk_capacity);
  walk_.width.reserve(walk_capacity);
  walk_.droplet.reserve(walk_capacity);
  walk_.band.reserve(static_cast<std::size_t>(band_half_width) + 2);
  splash_.smoothed.reserve(walk_capacity);
  splash_.candidates.reserve(kMaxSplashCandidates);
  // The splash's contrast map is at most this wide (landing_splash.cpp).
  const auto map_side = static_cast<std::size_t>(
      2 * (std::ceil(2.0 * params_.max_splash_radius_px_at_720p * rows_scale) + 1) + 2);
  splash_.map.reserve(map_side * map_side);
  splash_.samples.reserve((map_side / 3 + 1) * (map_side / 3 + 1));
  water_width_px_.clear();
  water_ground_.clear();
  jet_peak_grey_.clear();
  std::vector<cv::Point2d>& points = detection.points;
  constexpr double kRunTolerance = 6.0;
  int last_water_step = 0;
  double ground = 0.0;
  const int end_step = params_.end_test_step;
  int above = 0;
  bool end_found = false;
  std::size_t coherent_end = 0;
  for (int step_index = 0; scan >= 0 && scan < scan_size; scan += step, ++step_index) {
    // M_i: in the window around the previous point, the point of maximum
    // grey (averaged along the scan, so that a gap between droplets does not
    // lose the trace); for a flat-topped (saturated) jet, the middle of the
    // run of maximal values.
    const int centre = static_cast<int>(std::lround(cross));
    const int low = std::max(0, centre - half_window);
    const int high = std::min(cross_size - 1, centre + half_window);
    double values[64];
    const int count = std::min(64, high - low + 1);
    double best = -1.0;
    int best_index = 0;
    for (int index = 0; index < count; ++index) {
      double sum = 0.0;
      int samples = 0;
      for (int a = -half_along; a <= half_along; ++a) {
        const int s = scan + a;
        if (s < 0 || s >= scan_size) continue;
        sum += grey->at<std::uint8_t>(to_image(by_rows, s, low + index));
        ++samples;
      }
      values[index] = samples > 0 ? sum / samples : 0.0;
      if (values[index] > best) {
        best = values[index];
        best_index = index;
      }
    }
    int run_start = best_index;
    int run_end = best_index;
    while (run_start > 0 && values[run_start - 1] >= best - kRunTolerance) --run_start;
    while (run_end + 1 < count && values[run_end + 1] >= best - kRunTolerance) ++run_end;
    cross = low + 0.5 * (run_start + run_end);
    points.emplace_back(by_rows ? cv::Point2d(cross, scan) : cv::Point2d(scan, cross));
    colours.push_back(
        patch_colour(frame, by_rows, scan, static_cast<int>(std::lround(cross)), along));

    // Across the trace: the local ground (the band's median) and how wide
    // the water is here, for the jet's own width.
    const int band_low = std::max(0, static_cast<int>(std::lround(cross)) - band_half_width);
    const int band_high =
        std::min(cross_size - 1, static_cast<int>(std::lround(cross)) + band_half_width);
    band_values_.clear();
    for (int c = band_low; c <= band_high; ++c) {
      band_values_.push_back(grey->at<std::uint8_t>(to_image(by_rows, scan, c)));
    }
    // The ground changes slowly along the jet: its median every 4 steps.
    if (step_index % 4 == 0) {
      band_sorted_.assign(band_values_.begin(), band_values_.end());
      auto middle = band_sorted_.begin() + static_cast<std::ptrdiff_t>(band_sorted_.size() / 2);
      std::nth_element(band_sorted_.begin(), middle, band_sorted_.end());
      ground = *middle;
    }
    double width = 0.0;
    for (int c = band_low; c <= band_high; ++c) {
      if (band_values_[static_cast<std::size_t>(c - band_low)] <
          ground + params_.water_contrast_grey)
        continue;
      if (frame.channels() == 3) {
        const cv::Vec3b& pixel = frame.at<cv::Vec3b>(to_image(by_rows, scan, c));
        if (pixel[2] - pixel[0] > params_.max_red_over_blue) continue;  // fire-coloured, not water
      }
      width += 1.0;
    }
    water_width_px_.push_back(width);
    water_ground_.push_back(ground);
    jet_peak_grey_.push_back(best);
    if (colours.back().grey >= ground + params_.water_contrast_grey) last_water_step = step_index;
    // Eq 12: T1 = |D(M_i+3) - D(M_i)| + C(M_i+3 - M_i); the coherent jet
    // ends where T1 reaches Td for end_confirm_steps steps in a row. The
    // trace stops there: the walk along the path goes on beyond.
    if (step_index >= end_step && step_index == last_water_step) {
      const auto i = static_cast<std::size_t>(step_index - end_step);
      const auto j = static_cast<std::size_t>(step_index);
      const double t1 = std::abs(colours[j].grey - colours[i].grey) +
                        chromatic_aberration(colours[j], colours[i]);
      above = t1 >= params_.end_threshold ? above + 1 : 0;
      if (above >= params_.end_confirm_steps) {
        // The change lies between M_i and M_(i+k) of the first step above Td.
        end_found = true;
        coherent_end = i + 1 - static_cast<std::size_t>(params_.end_confirm_steps) +
                       static_cast<std::size_t>(end_step / 2);
        break;
      }
    }
    if (step_index - last_water_step > max_gap_steps) break;
  }
  const std::size_t water_end = static_cast<std::size_t>(last_water_step);
  if (!end_found) coherent_end = water_end;
  coherent_end = std::min(coherent_end, water_end);

  // Eq 13: least squares cross = a0 + a1 * scan over the coherent jet.
  constexpr std::size_t kMinPoints = 8;
  if (coherent_end + 1 < kMinPoints) return;
  double n = 0.0, sum_s = 0.0, sum_c = 0.0, sum_ss = 0.0, sum_sc = 0.0;
  for (std::size_t i = 0; i <= coherent_end; ++i) {
    const double s = by_rows ? points[i].y : points[i].x;
    const double c = by_rows ? points[i].x : points[i].y;
    n += 1.0;
    sum_s += s;
    sum_c += c;
    sum_ss += s * s;
    sum_sc += s * c;
  }
  const double determinant = n * sum_ss - sum_s * sum_s;
  if (std::abs(determinant) < 1e-9) return;
  detection.a0 = (sum_ss * sum_c - sum_s * sum_sc) / determinant;
  detection.a1 = (n * sum_sc - sum_s * sum_c) / determinant;

  // The coherent jet's own width across it (the scan crosses it obliquely)
  // and its contrast over the ground.
  std::vector<double>& sorted = band_sorted_;
  sorted.assign(water_width_px_.begin(),
                water_width_px_.begin() + static_cast<std::ptrdiff_t>(coherent_end + 1));
  auto median_width = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), median_width, sorted.end());
  const double jet_width_px =
      std::max(1.5, *median_width / std::sqrt(1.0 + detection.a1 * detection.a1));
  sorted.clear();
  for (std::size_t i = 0; i <= coherent_end; ++i) {
    sorted.push_back(jet_peak_grey_[i] - water_ground_[i]);
  }
  auto median_contrast = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), median_contrast, sorted.end());
  const double jet_contrast = *median_contrast;

  // The path beyond: a parabola about eq 13's line through the coherent jet.
  const cv::Point2d line_direction =
      by_rows ? cv::Point2d(detection.a1, 1.0) * step : cv::Point2d(1.0, detection.a1) * step;
  detail::JetPath path;
  if (!detail::fit_jet_path(points, coherent_end + 1, line_direction, path)) return;

  // The walk through the droplets to the water's end. It starts back inside
  // the coherent jet: the end test may have fired only past the splash.
  detail::WalkSettings walk_settings;
  walk_settings.jet_width_px = jet_width_px;
  walk_settings.droplet_contrast_grey =
      std::max(params_.water_contrast_grey, params_.droplet_contrast_share * jet_contrast);
  walk_settings.droplet_ground_sigmas = params_.droplet_ground_sigmas;
  walk_settings.water_contrast_grey = params_.water_contrast_grey;
  walk_settings.max_red_over_blue = params_.max_red_over_blue;
  walk_settings.band_half_width_px = band_half_width;
  walk_settings.corridor_growth = params_.corridor_growth;
  walk_settings.corridor_max_px =
      std::max(jet_width_px, params_.corridor_max_jet_widths * jet_width_px);
  walk_settings.max_gap_px = std::max(params_.walk_gap_jet_widths * jet_width_px,
                                      params_.walk_gap_px_at_720p * rows_scale);
  walk_settings.max_walk_px = diagonal_px;
  const double max_radius_px = params_.max_splash_radius_px_at_720p * rows_scale;
  const double coherent_end_a = path.along_of(points[coherent_end]);
  const double start_a = std::max(0.5 * coherent_end_a, coherent_end_a - 2.5 * max_radius_px);
  detail::WalkResult walk;
  detail::walk_path(frame, *grey, path, start_a, walk_settings, walk_, walk);

  // The splash: the first candidate along the walk that passes its checks.
  detail::SplashSettings splash_settings;
  splash_settings.max_radius_px = max_radius_px;
  splash_settings.min_radius_px =
      std::min(max_radius_px, std::max(0.5 * params_.min_splash_width_px_at_720p * rows_scale,
                                       0.5 * params_.splash_width_factor * jet_width_px));
  splash_settings.min_candidate_width_px = std::max(
      params_.min_splash_width_px_at_720p * rows_scale, kCandidateWidthFactor * jet_width_px);
  splash_settings.max_red_over_blue = params_.max_red_over_blue;
  splash_settings.jet_width_px = jet_width_px;
  detail::list_splash_candidates(walk, walk_, splash_settings, kMaxSplashCandidates, splash_);

  const auto score = [](double margin, double span) {
    return std::clamp(0.5 + 0.5 * margin / span, 0.0, 1.0);
  };
  detail::SplashFinding best;
  double best_confidence = -1.0;
  bool ambiguous = false;
  for (const detail::SplashCandidate& candidate : splash_.candidates) {
    detail::SplashFinding splash;
    detail::find_splash(frame, *grey, path, candidate, splash_settings, splash_, splash);
    if (!splash.located) continue;
    // A centre that left its own run of wide water was drawn to water
    // further on, which is a later candidate's to judge.
    const double radius = splash.radius_px;
    if (splash.along_a < candidate.first_a - 0.5 * radius ||
        splash.along_a > candidate.last_a + 0.5 * radius) {
      continue;
    }
    const double min_radius = splash_settings.min_radius_px;
    const double max_radius = splash_settings.max_radius_px;
    const double offset_limit = jet_width_px + kOffsetRadiusShare * radius;
    const double splash_contrast_limit = params_.max_splash_jet_contrast * jet_contrast;
    const detail::WaterShares beyond =
        detail::water_shares(walk, walk_, splash.along_a + kBeyondRadii * radius,
                             walk_settings.max_gap_px, splash_settings.min_candidate_width_px);
    const double edge =
        std::min({splash.centre_px.x, splash.centre_px.y, frame.cols - 1.0 - splash.centre_px.x,
                  frame.rows - 1.0 - splash.centre_px.y});
    // Each check scored 1 when passed with a comfortable margin, 0.5 at its
    // limit and 0 when failed by as much again.
    const double checks[] = {
        // Wider than the jet, no wider than the largest splash, and faded
        // within the search's reach.
        splash.radius_at_limit ? 0.0 : score(radius - min_radius, 0.5 * min_radius),
        score(max_radius - radius, 0.25 * max_radius),
        // Covered with mist and spray, not a run of droplets over ground,
        score(splash.disc_contrast - params_.min_splash_contrast_grey,
              params_.min_splash_contrast_grey),
        score(splash.coverage - params_.min_splash_coverage, 0.5 * params_.min_splash_coverage),
        // but translucent: fainter than the solid jet.
        score(splash_contrast_limit - splash.disc_contrast, 0.5 * splash_contrast_limit),
        // Reached by the stream, and holding far more water than it.
        score(splash.stream_share - params_.min_stream_share, params_.min_stream_share),
        score(params_.max_stream_share - splash.stream_share, 0.5 * params_.max_stream_share),
        // Its centre settled, on the jet's path, whole in the frame.
        score(kMaxLastShiftPx - splash.last_shift_px, kMaxLastShiftPx),
        score(offset_limit - std::abs(splash.path_offset_px), 0.5 * offset_limit),
        score(edge - radius, 0.5 * radius),
    };
    const double shape = *std::min_element(std::begin(checks), std::end(checks));
    // And the water ends there.
    const double ends = score(kMaxWaterBeyond - beyond.water, 0.5 * kMaxWaterBeyond);
    const double confidence = std::min(shape, ends);
    if (confidence > best_confidence) {
      best_confidence = confidence;
      best = splash;
    }
    if (confidence >= params_.min_confidence) break;
    // A splash but for water beyond it that is not the stream going on
    // (which would make it a clump of droplets): either it is the landing
    // point with something bright beyond, or something bright under the jet
    // with the landing point further on. Neither is sure.
    if (shape >= params_.min_confidence && beyond.stream < kMaxWaterBeyond) {
      ambiguous = true;
      break;
    }
  }

  points.resize(coherent_end + 1);
  if (best_confidence < 0.0) {
    detection.landing_px = path.at(walk.last_water_a);
    detection.splash_centre_px = detection.landing_px;
    detection.status =
        walk.left_frame ? LandingStatus::splash_left_frame : LandingStatus::trace_lost;
    return;
  }
  detection.splash_centre_px = best.centre_px;
  detection.splash_radius_px = best.radius_px;
  // Across the path, the splash's centroid and the path's own prediction
  // there err independently and by about as much: their mean. This is eq 14
  // with the fitted parabola in place of eq 13's line, which a bowed jet
  // leaves by up to its bow.
  detection.landing_px = best.centre_px - 0.5 * best.path_offset_px * path.across(best.along_a);
  for (double a = coherent_end_a + 4.0; a < best.along_a; a += 4.0) points.push_back(path.at(a));
  detection.confidence = best_confidence;
  detection.found = detection.confidence >= params_.min_confidence;
  if (detection.found) {
    detection.status = LandingStatus::landed;
  } else if (ambiguous) {
    detection.status = LandingStatus::ambiguous;
  } else {
    const double edge =
        std::min({best.centre_px.x, best.centre_px.y, frame.cols - 1.0 - best.centre_px.x,
                  frame.rows - 1.0 - best.centre_px.y});
    detection.status = walk.left_frame && edge < best.radius_px ? LandingStatus::splash_left_frame
                                                                : LandingStatus::no_splash;
  }
}

}  // namespace firetrack::vision
