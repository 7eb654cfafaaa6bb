#include "firetrack/vision/landing_detector.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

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

LandingPointDetector::LandingPointDetector(const LandingDetectorParams& params)
    : params_(params), kernel_(cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3))) {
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
  const cv::Mat* grey = &frame;
  if (frame.channels() == 3) {
    // OpenCV's BGR-to-grey weights are eq 10's.
    cv::cvtColor(frame, grey_, cv::COLOR_BGR2GRAY);
    grey = &grey_;
  }
  const int reduction = params_.reduction;
  if (reduction > 1 && grey->cols >= 2 * reduction && grey->rows >= 2 * reduction) {
    cv::resize(*grey, reduced_, cv::Size(grey->cols / reduction, grey->rows / reduction), 0, 0,
               cv::INTER_AREA);
  } else {
    grey->copyTo(reduced_);
  }
  const double scale = static_cast<double>(grey->cols) / reduced_.cols;
  compute_grey_statistics(reduced_, statistics_);
  detection.verdict = judge_frame(statistics_, params_.quality);
  if (detection.verdict != FrameVerdict::usable) return;

  // Binarisation and removal of impurity points.
  const double threshold =
      statistics_.median +
      std::max(params_.min_contrast_grey, params_.threshold_sigmas * statistics_.robust_sigma);
  cv::threshold(reduced_, binary_, std::min(threshold, 254.0), 255, cv::THRESH_BINARY);
  cv::morphologyEx(binary_, binary_, cv::MORPH_OPEN, kernel_);
  const int label_count =
      cv::connectedComponentsWithStats(binary_, labels_, stats_, centroids_, 8, CV_32S);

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

  const int half_window = std::max(
      2, static_cast<int>(std::lround(params_.window_half_width_px_at_720p * frame.rows / 720.0)));
  const int along = params_.along_average_px;
  const int half_along = along / 2;
  int scan = std::clamp(static_cast<int>(std::lround(by_rows ? nozzle_px.y : nozzle_px.x)), 0,
                        scan_size - 1);
  double cross = std::clamp(by_rows ? nozzle_px.x : nozzle_px.y, 0.0, cross_size - 1.0);

  // Trace M_i: in each step's window around the previous point, the point
  // of maximum grey (averaged along the scan); for a flat-topped (saturated)
  // jet, the middle of the run of maximal values.
  constexpr double kRunTolerance = 6.0;
  std::vector<PatchColour>& colours = trace_colours_;
  colours.clear();
  for (; scan >= 0 && scan < scan_size; scan += step) {
    const int centre = static_cast<int>(std::lround(cross));
    const int low = std::max(0, centre - half_window);
    const int high = std::min(cross_size - 1, centre + half_window);
    double best = -1.0;
    int best_cross = centre;
    double values[64];
    const int count = std::min(64, high - low + 1);
    for (int index = 0; index < count; ++index) {
      double sum = 0.0;
      int samples = 0;
      for (int a = -half_along; a <= half_along; ++a) {
        const int s = scan + a;
        if (s < 0 || s >= scan_size) continue;
        const cv::Point point = to_image(by_rows, s, low + index);
        sum += grey->at<std::uint8_t>(point);
        ++samples;
      }
      values[index] = samples > 0 ? sum / samples : 0.0;
      if (values[index] > best) {
        best = values[index];
        best_cross = low + index;
      }
    }
    int run_start = best_cross - low;
    int run_end = run_start;
    while (run_start > 0 && values[run_start - 1] >= best - kRunTolerance) --run_start;
    while (run_end + 1 < count && values[run_end + 1] >= best - kRunTolerance) ++run_end;
    cross = low + 0.5 * (run_start + run_end);
    detection.points.emplace_back(by_rows ? cv::Point2d(cross, scan) : cv::Point2d(scan, cross));
    colours.push_back(
        patch_colour(frame, by_rows, scan, static_cast<int>(std::lround(cross)), along));
  }

  // Eq 12: T1 = |D(M_i+3) - D(M_i)| + C(M_i+3 - M_i); the jet ends where T1
  // reaches Td for end_confirm_steps steps in a row.
  const std::size_t k = static_cast<std::size_t>(params_.end_test_step);
  std::size_t end_index = colours.size();
  int above = 0;
  for (std::size_t i = 0; i + k < colours.size(); ++i) {
    const double t1 = std::abs(colours[i + k].grey - colours[i].grey) +
                      chromatic_aberration(colours[i + k], colours[i]);
    above = t1 >= params_.end_threshold ? above + 1 : 0;
    if (above >= params_.end_confirm_steps) {
      // The change lies between M_i and M_(i+k) of the first step above Td.
      end_index = i + 1 - static_cast<std::size_t>(params_.end_confirm_steps) + k / 2;
      break;
    }
  }
  // A trace that runs off the image without ending: the landing is not in view.
  if (end_index >= colours.size()) return;
  detection.points.resize(end_index + 1);

  // Eq 13: least squares cross = a0 + a1 * scan over the trajectory points.
  double n = 0.0, sum_s = 0.0, sum_c = 0.0, sum_ss = 0.0, sum_sc = 0.0;
  for (const cv::Point2d& point : detection.points) {
    const double s = by_rows ? point.y : point.x;
    const double c = by_rows ? point.x : point.y;
    n += 1.0;
    sum_s += s;
    sum_c += c;
    sum_ss += s * s;
    sum_sc += s * c;
  }
  const double determinant = n * sum_ss - sum_s * sum_s;
  constexpr double kMinPoints = 8.0;
  if (n < kMinPoints || std::abs(determinant) < 1e-9) return;
  detection.a0 = (sum_ss * sum_c - sum_s * sum_sc) / determinant;
  detection.a1 = (n * sum_sc - sum_s * sum_c) / determinant;

  // Eq 14: the landing point lies on the fitted line, where the jet ends.
  const cv::Point2d& end = detection.points.back();
  const double end_scan = by_rows ? end.y : end.x;
  const double end_cross = detection.a0 + detection.a1 * end_scan;
  detection.landing_px =
      by_rows ? cv::Point2d(end_cross, end_scan) : cv::Point2d(end_scan, end_cross);

  // The splash: bright pixels of the binarised frame around the landing point.
  const double search_px = params_.splash_search_fraction * diagonal_px / scale;
  const cv::Point2d landing_reduced = detection.landing_px * (1.0 / scale);
  const cv::Rect search_box =
      cv::Rect(static_cast<int>(landing_reduced.x - search_px),
               static_cast<int>(landing_reduced.y - search_px), static_cast<int>(2 * search_px) + 1,
               static_cast<int>(2 * search_px) + 1) &
      cv::Rect(0, 0, binary_.cols, binary_.rows);
  double splash_count = 0.0;
  cv::Point2d splash_sum(0.0, 0.0);
  for (int row = search_box.y; row < search_box.br().y; ++row) {
    const std::uint8_t* pixels = binary_.ptr<std::uint8_t>(row);
    for (int column = search_box.x; column < search_box.br().x; ++column) {
      if (pixels[column] == 0) continue;
      if (std::hypot(column - landing_reduced.x, row - landing_reduced.y) > search_px) continue;
      splash_count += 1.0;
      splash_sum += cv::Point2d(column, row);
    }
  }
  detection.splash_centre_px =
      splash_count > 0.0 ? splash_sum * (scale / splash_count) : detection.landing_px;
  detection.splash_radius_px = std::sqrt(splash_count / CV_PI) * scale;

  // Confidence: a long trace that fits its line closely.
  double squared_residuals = 0.0;
  for (const cv::Point2d& point : detection.points) {
    const double s = by_rows ? point.y : point.x;
    const double c = by_rows ? point.x : point.y;
    const double residual = c - (detection.a0 + detection.a1 * s);
    squared_residuals += residual * residual;
  }
  const double rms_px = std::sqrt(squared_residuals / n);
  const double length_score = std::clamp(n / (0.15 * scan_size), 0.0, 1.0);
  const double fit_score = std::clamp(1.0 - rms_px / half_window, 0.0, 1.0);
  detection.confidence = 0.5 * (length_score + fit_score);
  detection.found = true;
}

}  // namespace firetrack::vision
