#include "firetrack/vision/landing_detector.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "grey_frames.hpp"

namespace firetrack::vision {

namespace {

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
}

void LandingPointDetector::detect(const cv::Mat& frame, const cv::Point2d& nozzle_px,
                                  JetDetection& detection) {
  detection.found = false;
  detection.points.clear();
  detection.confidence = 0.0;
  detection.splash_radius_px = 0.0;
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
       {&water_width_px_, &water_cross_px_, &water_ground_, &band_values_, &band_sorted_}) {
    buffer->reserve(capacity);
  }
  trace_colours_.reserve(capacity);
  detection.points.reserve(capacity);
  water_width_px_.clear();
  water_ground_.clear();
  water_cross_px_.clear();
  std::vector<cv::Point2d>& points = detection.points;
  constexpr double kRunTolerance = 6.0;
  int last_water_step = 0;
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
    // the water is here. The splash is where it widens.
    const int band_low = std::max(0, static_cast<int>(std::lround(cross)) - band_half_width);
    const int band_high =
        std::min(cross_size - 1, static_cast<int>(std::lround(cross)) + band_half_width);
    band_values_.clear();
    for (int c = band_low; c <= band_high; ++c) {
      band_values_.push_back(grey->at<std::uint8_t>(to_image(by_rows, scan, c)));
    }
    band_sorted_.assign(band_values_.begin(), band_values_.end());
    auto middle = band_sorted_.begin() + static_cast<std::ptrdiff_t>(band_sorted_.size() / 2);
    std::nth_element(band_sorted_.begin(), middle, band_sorted_.end());
    const double ground = *middle;
    double width = 0.0;
    double cross_sum = 0.0;
    for (int c = band_low; c <= band_high; ++c) {
      if (band_values_[static_cast<std::size_t>(c - band_low)] <
          ground + params_.water_contrast_grey)
        continue;
      if (frame.channels() == 3) {
        const cv::Vec3b& pixel = frame.at<cv::Vec3b>(to_image(by_rows, scan, c));
        if (pixel[2] - pixel[0] > params_.max_red_over_blue) continue;  // fire-coloured, not water
      }
      width += 1.0;
      cross_sum += c;
    }
    water_width_px_.push_back(width);
    water_ground_.push_back(ground);
    water_cross_px_.push_back(width > 0.0 ? cross_sum / width : cross);
    if (colours.back().grey >= ground + params_.water_contrast_grey) last_water_step = step_index;
    if (step_index - last_water_step > max_gap_steps) break;
  }
  const std::size_t water_end = static_cast<std::size_t>(last_water_step);

  // Eq 12: T1 = |D(M_i+3) - D(M_i)| + C(M_i+3 - M_i); the coherent jet ends
  // where T1 reaches Td for end_confirm_steps steps in a row.
  const std::size_t k = static_cast<std::size_t>(params_.end_test_step);
  std::size_t coherent_end = water_end;
  int above = 0;
  for (std::size_t i = 0; i + k <= water_end; ++i) {
    const double t1 = std::abs(colours[i + k].grey - colours[i].grey) +
                      chromatic_aberration(colours[i + k], colours[i]);
    above = t1 >= params_.end_threshold ? above + 1 : 0;
    if (above >= params_.end_confirm_steps) {
      // The change lies between M_i and M_(i+k) of the first step above Td.
      coherent_end = i + 1 - static_cast<std::size_t>(params_.end_confirm_steps) + k / 2;
      break;
    }
  }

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

  // The splash: beyond the coherent jet, where the water is widest, if that
  // is clearly wider than the jet itself.
  std::vector<double>& sorted = band_sorted_;
  sorted.assign(water_width_px_.begin(),
                water_width_px_.begin() + static_cast<std::ptrdiff_t>(coherent_end + 1));
  auto median_width = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), median_width, sorted.end());
  const double splash_min_width = std::max(params_.splash_width_factor * *median_width,
                                           params_.min_splash_width_px_at_720p * rows_scale);
  std::size_t widest_step = coherent_end;
  for (std::size_t i = coherent_end; i <= water_end; ++i) {
    if (water_width_px_[i] >= water_width_px_[widest_step]) widest_step = i;
  }
  const double widest = water_width_px_[widest_step];
  const bool have_splash = widest >= splash_min_width;
  // Its core: the steps around the widest at least half as wide (gaps of up
  // to kMaxGap steps bridged). A circle's chords there are symmetric about
  // its centre, while the droplets arriving from the nozzle's side, which
  // would pull a plain centroid back, are narrower.
  constexpr std::size_t kMaxGap = 2;
  std::size_t core_first = widest_step;
  std::size_t core_last = widest_step;
  for (std::size_t i = widest_step; i-- > coherent_end / 2 && core_first - i <= kMaxGap + 1;) {
    if (water_width_px_[i] >= 0.5 * widest) core_first = i;
  }
  for (std::size_t i = widest_step + 1; i <= water_end && i - core_last <= kMaxGap + 1; ++i) {
    if (water_width_px_[i] >= 0.5 * widest) core_last = i;
  }

  double landing_scan = 0.0;
  double landing_cross = 0.0;
  if (have_splash) {
    double weight = 0.0, scan_sum = 0.0, cross_sum = 0.0;
    for (std::size_t i = core_first; i <= core_last; ++i) {
      const double w = water_width_px_[i];
      if (w < 0.5 * widest) continue;
      weight += w;
      scan_sum += w * (by_rows ? points[i].y : points[i].x);
      cross_sum += w * water_cross_px_[i];
    }
    landing_scan = scan_sum / weight;
    landing_cross = cross_sum / weight;
    detection.splash_radius_px = 0.5 * widest;
    // Where the jet arrives at an angle to the scan, the droplets just
    // before the splash share its columns (or rows); a few mean-shift steps
    // over the water within the splash's radius settle on its centre.
    const double ground = water_ground_[widest_step];
    const double radius = std::max(2.0, 1.0 * detection.splash_radius_px);
    cv::Point2d centre = by_rows ? cv::Point2d(landing_cross, landing_scan)
                                 : cv::Point2d(landing_scan, landing_cross);
    for (int iteration = 0; iteration < 4; ++iteration) {
      const cv::Rect box =
          cv::Rect(static_cast<int>(centre.x - radius), static_cast<int>(centre.y - radius),
                   static_cast<int>(2.0 * radius) + 1, static_cast<int>(2.0 * radius) + 1) &
          cv::Rect(0, 0, frame.cols, frame.rows);
      double count = 0.0;
      cv::Point2d sum(0.0, 0.0);
      for (int row = box.y; row < box.br().y; ++row) {
        const std::uint8_t* grey_row = grey->ptr<std::uint8_t>(row);
        for (int column = box.x; column < box.br().x; ++column) {
          if (grey_row[column] < ground + params_.water_contrast_grey) continue;
          if (std::hypot(column - centre.x, row - centre.y) > radius) continue;
          if (frame.channels() == 3) {
            const cv::Vec3b& pixel = frame.at<cv::Vec3b>(row, column);
            if (pixel[2] - pixel[0] > params_.max_red_over_blue) continue;
          }
          // Weighted by contrast: the spray is densest at the centre.
          const double weight = grey_row[column] - ground;
          count += weight;
          sum += weight * cv::Point2d(column, row);
        }
      }
      if (count <= 0.0) break;
      centre = sum * (1.0 / count);
    }
    landing_scan = by_rows ? centre.y : centre.x;
    landing_cross = by_rows ? centre.x : centre.y;
  } else {
    // No splash to see (small at long range): the water's end on the line.
    landing_scan = by_rows ? points[water_end].y : points[water_end].x;
    landing_cross = detection.a0 + detection.a1 * landing_scan;
  }
  // Eq 14: where the splash lies on the fitted line (within half the jet's
  // width), the landing point is the line's point there; a jet bowed by
  // wind leaves the line, and then the splash's own centre is the better
  // estimate.
  const double on_line = detection.a0 + detection.a1 * landing_scan;
  if (std::abs(landing_cross - on_line) <= 0.5 * *median_width) landing_cross = on_line;
  detection.landing_px =
      by_rows ? cv::Point2d(landing_cross, landing_scan) : cv::Point2d(landing_scan, landing_cross);
  detection.splash_centre_px = detection.landing_px;
  points.resize(water_end + 1);

  // Confidence: a long coherent jet that fits its line closely, ending in a splash.
  double squared_residuals = 0.0;
  for (std::size_t i = 0; i <= coherent_end; ++i) {
    const double s = by_rows ? points[i].y : points[i].x;
    const double c = by_rows ? points[i].x : points[i].y;
    const double residual = c - (detection.a0 + detection.a1 * s);
    squared_residuals += residual * residual;
  }
  const double rms_px = std::sqrt(squared_residuals / n);
  const double length_score = std::clamp(n / (0.15 * scan_size), 0.0, 1.0);
  const double fit_score = std::clamp(1.0 - rms_px / half_window, 0.0, 1.0);
  const double splash_score = have_splash ? 1.0 : 0.5;
  detection.confidence = (length_score + fit_score + splash_score) / 3.0;
  detection.found = true;
}

}  // namespace firetrack::vision
