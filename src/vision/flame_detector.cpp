#include "firetrack/vision/flame_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "binary_morphology.hpp"
#include "grey_frames.hpp"

namespace firetrack::vision {

namespace {

constexpr double kReferencePixels = 1280.0 * 720.0;

double clamp01(double value) { return std::clamp(value, 0.0, 1.0); }

// Each reduced pixel the brightest of its block at full resolution: a far
// fire a few pixels across keeps its peak (an average would dim it below
// the threshold), while the background's statistics come from the
// averaged copy.
void reduce_by_maximum(const cv::Mat& grey, cv::Size reduced_to, cv::Mat& out) {
  out.create(reduced_to, CV_8U);
  const int block_x = grey.cols / reduced_to.width;
  const int block_y = grey.rows / reduced_to.height;
  for (int y = 0; y < reduced_to.height; ++y) {
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    std::fill(o, o + reduced_to.width, std::uint8_t{0});
    for (int dy = 0; dy < block_y; ++dy) {
      const std::uint8_t* in = grey.ptr<std::uint8_t>(y * block_y + dy);
      for (int x = 0; x < reduced_to.width; ++x) {
        const std::uint8_t* block = in + x * block_x;
        for (int dx = 0; dx < block_x; ++dx) o[x] = std::max(o[x], block[dx]);
      }
    }
  }
}

// A smaller blob just above a flame, within its width and less than its
// height over its top, is a puff the flame has shed (the intermittent zone above a
// fire's continuous flame) or a tongue the threshold cut off: part of that
// flame, not another fire. Merged into the lower one, whose base stays.
void merge_puffs_into_flames(std::vector<FlameCandidate>& candidates) {
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t lower = 0; lower < candidates.size() && !merged; ++lower) {
      for (std::size_t upper = 0; upper < candidates.size() && !merged; ++upper) {
        if (upper == lower) continue;
        FlameCandidate& flame = candidates[lower];
        const FlameCandidate& puff = candidates[upper];
        if (puff.bottom_px.y >= flame.bottom_px.y) continue;
        const cv::Rect& f = flame.bbox_px;
        const cv::Rect& p = puff.bbox_px;
        const int gap_px = f.y - p.br().y;
        const bool above = gap_px <= f.height && p.br().y <= f.br().y - f.height / 2;
        const bool within = p.x < f.br().x + f.width / 2 && p.br().x > f.x - f.width / 2;
        // A shed puff is smaller than its flame and no wider.
        const bool smaller = puff.area_px <= flame.area_px && p.width <= f.width;
        if (!above || !within || !smaller) continue;
        const double area = flame.area_px + puff.area_px;
        flame.centroid_px =
            (flame.centroid_px * flame.area_px + puff.centroid_px * puff.area_px) / area;
        flame.mean_intensity =
            (flame.mean_intensity * flame.area_px + puff.mean_intensity * puff.area_px) / area;
        flame.area_px = area;
        flame.peak_intensity = std::max(flame.peak_intensity, puff.peak_intensity);
        flame.radiant_sum += puff.radiant_sum;
        flame.confidence = std::max(flame.confidence, puff.confidence);
        // The union's width is not the base's: the box keeps the base's
        // width, grown upward to the puff.
        const int top = std::min(f.y, p.y);
        flame.bbox_px = cv::Rect(f.x, top, f.width, f.br().y - top);
        candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(upper));
        merged = true;
      }
    }
  }
}

// Where `level` is crossed between a pixel at `inside` and its neighbour
// at `outside` one pixel further out, as a share of that pixel: the edge of
// a blurred body lies where its brightness falls through half its height.
double crossing_share(double inside, double outside, double level) {
  if (!(inside > outside)) return 0.0;
  return std::clamp((inside - level) / (inside - outside), 0.0, 1.0);
}

// The flame's base, where it meets the ground, in an image whose down is
// the way down: its lowest extent and its rows' edges from there up, each
// to a fraction of a pixel, since a far fire is a few pixels across and one
// pixel of its base is a fifth of a metre on the ground. Also the widest of
// the band's rows.
void measure_base(const cv::Mat& grey, int min_u, int max_u, int min_v, int max_v, int band_rows,
                  double level, FlameCandidate& candidate) {
  candidate.base_row_count = 0;
  candidate.base_band_rows = 0;
  candidate.base_width_px = 0.0;
  double band_sum_u = 0.0;
  double band_count = 0.0;
  for (int row = max_v; row >= min_v && candidate.base_row_count < FlameCandidate::kMaxBaseRows;
       --row) {
    const std::uint8_t* pixels = grey.ptr<std::uint8_t>(row);
    const bool in_band = max_v - row < band_rows;
    int left = -1;
    int right = -1;
    for (int column = min_u; column <= max_u; ++column) {
      if (pixels[column] < level) continue;
      if (left < 0) left = column;
      right = column;
      if (in_band) {
        band_sum_u += column;
        band_count += 1.0;
      }
    }
    if (left < 0) continue;
    FlameCandidate::Row& edges = candidate.base_rows[candidate.base_row_count++];
    const double left_px =
        left - (left > 0 ? crossing_share(pixels[left], pixels[left - 1], level) : 0.0);
    const double right_px =
        right +
        (right + 1 < grey.cols ? crossing_share(pixels[right], pixels[right + 1], level) : 0.0);
    edges.left_px = {left_px, static_cast<double>(row)};
    edges.right_px = {right_px, static_cast<double>(row)};
    const double width_px = right_px - left_px;
    if (!in_band) continue;
    candidate.base_band_rows = candidate.base_row_count;
    candidate.base_width_px = std::max(candidate.base_width_px, width_px);
  }
  // The lowest extent: below the lowest row at level, the brightest
  // column's fall through it. Its column is where the base's outline is
  // lowest. Across, the base's centre is the band's lit pixels' mean
  // column (a ragged bottom row's middle is not).
  const std::uint8_t* bottom = grey.ptr<std::uint8_t>(max_v);
  int lowest_column = min_u;
  for (int column = min_u; column <= max_u; ++column) {
    if (bottom[column] > bottom[lowest_column]) lowest_column = column;
  }
  double lowest_v = static_cast<double>(max_v);
  if (max_v + 1 < grey.rows) {
    lowest_v += crossing_share(bottom[lowest_column],
                               grey.ptr<std::uint8_t>(max_v + 1)[lowest_column], level);
  }
  candidate.bottom_px = {band_sum_u / std::max(band_count, 1.0), lowest_v};
}

// The grey level at a point between pixel centres, 0 off the image; at a
// pixel's centre exactly that pixel's.
std::uint8_t sample_bilinear(const cv::Mat& grey, const cv::Point2d& point_px) {
  const double left = std::floor(point_px.x);
  const double top = std::floor(point_px.y);
  const double share_x = point_px.x - left;
  const double share_y = point_px.y - top;
  const auto at = [&](double column, double row) -> double {
    if (column < 0.0 || row < 0.0 || column >= grey.cols || row >= grey.rows) return 0.0;
    return grey.at<std::uint8_t>(static_cast<int>(row), static_cast<int>(column));
  };
  const double value =
      (1.0 - share_y) * ((1.0 - share_x) * at(left, top) + share_x * at(left + 1.0, top)) +
      share_y * ((1.0 - share_x) * at(left, top + 1.0) + share_x * at(left + 1.0, top + 1.0));
  return cv::saturate_cast<std::uint8_t>(value);
}

// The way down at the blob, a unit vector; the image's own where not known.
cv::Point2d base_direction(const ImageDown* down, const cv::Point2d& centroid_px) {
  const cv::Point2d image_down(0.0, 1.0);
  if (down == nullptr) return image_down;
  const std::optional<cv::Point2d> direction = down->at(centroid_px);
  if (!direction) return image_down;
  const double length = std::hypot(direction->x, direction->y);
  if (!(length > 1e-9) || !std::isfinite(length)) return image_down;
  return *direction / length;
}

}  // namespace

FlameDetector::FlameDetector(const FlameDetectorParams& params) : params_(params) {
  params_.reduction = std::clamp(params_.reduction, 1, 4);
}

// The blob's base measured with `down` as the down of the image: the blob
// resampled onto a grid whose columns run down and whose rows run across
// (left to right as the image's when down is the image's own), one pixel
// of margin about its lit extent, and what is found there mapped back.
// With the image's own down the grid is the image's pixels themselves.
void FlameDetector::measure_upright(const cv::Mat& grey, const cv::Rect& roi, double level,
                                    const cv::Point2d& down, FlameCandidate& candidate) {
  const cv::Point2d across(down.y, -down.x);
  // The grid is anchored on the lit pixel farthest down, so that it passes
  // through that pixel's centre and, where the way down is near a column,
  // close to its neighbours' about the base: a far fire's base is a pixel
  // or two, and resampling it between pixel centres would blur it.
  cv::Point2d anchor(roi.x, roi.y);
  double anchor_down = std::numeric_limits<double>::lowest();
  for (int row = roi.y; row < roi.br().y; ++row) {
    const std::uint8_t* pixels = grey.ptr<std::uint8_t>(row);
    for (int column = roi.x; column < roi.br().x; ++column) {
      if (pixels[column] < level) continue;
      const double along = cv::Point2d(column, row).dot(down);
      if (along > anchor_down + 1e-9) {
        anchor_down = along;
        anchor = cv::Point2d(column, row);
      }
    }
  }
  double min_across = std::numeric_limits<double>::max();
  double max_across = std::numeric_limits<double>::lowest();
  double min_down = min_across;
  double max_down = max_across;
  for (int row = roi.y; row < roi.br().y; ++row) {
    const std::uint8_t* pixels = grey.ptr<std::uint8_t>(row);
    for (int column = roi.x; column < roi.br().x; ++column) {
      if (pixels[column] < level) continue;
      const cv::Point2d offset = cv::Point2d(column, row) - anchor;
      min_across = std::min(min_across, offset.dot(across));
      max_across = std::max(max_across, offset.dot(across));
      min_down = std::min(min_down, offset.dot(down));
      max_down = std::max(max_down, offset.dot(down));
    }
  }
  // Whole grid steps from the anchor, so that with the image's own down
  // every grid point is a pixel's centre.
  const double first_across = std::floor(min_across + 1e-9) - 1.0;
  const double first_down = std::floor(min_down + 1e-9) - 1.0;
  const int columns = static_cast<int>(std::ceil(max_across - 1e-9) - first_across) + 2;
  const int rows = static_cast<int>(std::ceil(max_down - 1e-9) - first_down) + 2;
  const cv::Point2d origin = anchor + first_across * across + first_down * down;
  // Into a buffer that only grows, so that steady-state detection allocates
  // nothing.
  if (upright_.rows < rows || upright_.cols < columns) {
    upright_.create(std::max(rows, upright_.rows), std::max(columns, upright_.cols), CV_8U);
  }
  cv::Mat grid = upright_(cv::Rect(0, 0, columns, rows));
  for (int row = 0; row < rows; ++row) {
    std::uint8_t* out = grid.ptr<std::uint8_t>(row);
    for (int column = 0; column < columns; ++column) {
      out[column] = sample_bilinear(grey, origin + column * across + row * down);
    }
  }

  // The lit rows inside the margin.
  int min_v = rows - 1;
  int max_v = 0;
  for (int row = 1; row + 1 < rows; ++row) {
    const std::uint8_t* pixels = grid.ptr<std::uint8_t>(row);
    for (int column = 1; column + 1 < columns; ++column) {
      if (pixels[column] < level) continue;
      min_v = std::min(min_v, row);
      max_v = std::max(max_v, row);
      break;
    }
  }
  candidate.base_row_count = 0;
  candidate.base_band_rows = 0;
  candidate.base_width_px = 0.0;
  if (max_v < min_v) {
    candidate.bottom_px = candidate.centroid_px;
    return;
  }
  const int height = max_v - min_v + 1;
  const int band_rows =
      std::max(2, static_cast<int>(std::lround(params_.base_band_fraction * height)));
  measure_base(grid, 1, columns - 2, min_v, max_v, band_rows, level, candidate);
  const auto to_image = [&](const cv::Point2d& point) {
    return origin + point.x * across + point.y * down;
  };
  candidate.bottom_px = to_image(candidate.bottom_px);
  for (int k = 0; k < candidate.base_row_count; ++k) {
    FlameCandidate::Row& edges = candidate.base_rows[static_cast<std::size_t>(k)];
    edges.left_px = to_image(edges.left_px);
    edges.right_px = to_image(edges.right_px);
  }
}

void FlameDetector::measure_blob(const cv::Mat& grey, const cv::Rect& reduced_bbox,
                                 double threshold, double background, const ImageDown* down,
                                 FlameCandidate& candidate) {
  const int reduction = params_.reduction;
  // The blob at full resolution, with a margin for what the reduction blurred.
  const cv::Rect roi =
      cv::Rect(reduced_bbox.x * reduction - reduction, reduced_bbox.y * reduction - reduction,
               (reduced_bbox.width + 2) * reduction, (reduced_bbox.height + 2) * reduction) &
      cv::Rect(0, 0, grey.cols, grey.rows);

  int peak = 0;
  for (int row = roi.y; row < roi.br().y; ++row) {
    const std::uint8_t* pixels = grey.ptr<std::uint8_t>(row);
    for (int column = roi.x; column < roi.br().x; ++column)
      peak = std::max<int>(peak, pixels[column]);
  }
  // Measure the blob at half its own height above the background: for a
  // blurred edge that level crosses at the edge itself, so the base found is
  // not pushed down by the flame's glow.
  const double level = std::max(threshold, background + 0.5 * (peak - background));

  double area = 0.0;
  double sum_intensity = 0.0;
  double sum_u = 0.0;
  double sum_v = 0.0;
  int min_u = roi.br().x;
  int max_u = roi.x - 1;
  int min_v = roi.br().y;
  int max_v = roi.y - 1;
  for (int row = roi.y; row < roi.br().y; ++row) {
    const std::uint8_t* pixels = grey.ptr<std::uint8_t>(row);
    for (int column = roi.x; column < roi.br().x; ++column) {
      if (pixels[column] < level) continue;
      area += 1.0;
      sum_intensity += pixels[column];
      sum_u += column;
      sum_v += row;
      min_u = std::min(min_u, column);
      max_u = std::max(max_u, column);
      min_v = std::min(min_v, row);
      max_v = std::max(max_v, row);
    }
  }
  if (area <= 0.0) {
    candidate.area_px = 0.0;
    return;
  }
  const int height = max_v - min_v + 1;
  candidate.centroid_px = {sum_u / area, sum_v / area};
  measure_upright(grey, roi, level, base_direction(down, candidate.centroid_px), candidate);
  candidate.bbox_px = cv::Rect(min_u, min_v, max_u - min_u + 1, height);
  candidate.area_px = area;
  candidate.peak_intensity = peak;
  candidate.mean_intensity = sum_intensity / area;

  const int margin =
      std::max(2, static_cast<int>(0.25 * std::max(candidate.bbox_px.width, height)));
  const cv::Rect around = cv::Rect(min_u - margin, min_v - margin,
                                   candidate.bbox_px.width + 2 * margin, height + 2 * margin) &
                          cv::Rect(0, 0, grey.cols, grey.rows);
  double radiant = 0.0;
  for (int row = around.y; row < around.br().y; ++row) {
    const std::uint8_t* pixels = grey.ptr<std::uint8_t>(row);
    for (int column = around.x; column < around.br().x; ++column)
      radiant += std::max(0.0, pixels[column] - background);
  }
  candidate.radiant_sum = radiant;
}

void FlameDetector::detect(const cv::Mat& frame, FlameDetection& detection, const ImageDown* down) {
  detection.candidates.clear();
  detection.background_grey = 0.0;
  detection.threshold_grey = 0.0;
  if (!is_supported_frame(frame)) {
    detection.verdict = FrameVerdict::invalid;
    return;
  }
  const GreyFrames frames = make_grey_frames(frame, params_.reduction, grey_, reduced_);
  const cv::Mat* grey = frames.full;
  const double scale = frames.scale;

  compute_grey_statistics(reduced_, statistics_);
  detection.verdict = judge_frame(statistics_, params_.quality);
  detection.background_grey = statistics_.median;
  const double threshold =
      std::clamp(statistics_.median + params_.threshold_sigmas * statistics_.robust_sigma,
                 static_cast<double>(params_.min_threshold_grey),
                 static_cast<double>(params_.max_threshold_grey));
  detection.threshold_grey = threshold;
  if (detection.verdict != FrameVerdict::usable) return;

  if (reduced_.size() != grey->size()) {
    reduce_by_maximum(*grey, reduced_.size(), brightest_);
  } else {
    grey->copyTo(brightest_);
  }
  cv::threshold(brightest_, binary_, threshold, 255, cv::THRESH_BINARY);
  // The paper's dilate/erode clean-up, its closing only: it joins a flame's
  // tongues into one blob. An opening would also wipe out a far fire a few
  // pixels across; specks of noise and glints are left to the area filter.
  dilate_3x3(binary_, cleaned_, scratch_);
  erode_3x3(cleaned_, binary_, scratch_);
  const int label_count = cv::connectedComponentsWithStats(binary_, labels_, stats_, centroids_, 8,
                                                           CV_32S, cv::CCL_GRANA);

  const double frame_pixels = static_cast<double>(grey->total());
  const double min_area = params_.min_area_px_at_720p * frame_pixels / kReferencePixels;
  const double max_area = params_.max_area_fraction * frame_pixels;
  for (int label = 1; label < label_count; ++label) {
    const double reduced_area = stats_.at<int>(label, cv::CC_STAT_AREA);
    const double approximate_area = reduced_area * scale * scale;
    if (approximate_area < 0.5 * min_area || approximate_area > max_area) continue;
    const cv::Rect reduced_bbox(
        stats_.at<int>(label, cv::CC_STAT_LEFT), stats_.at<int>(label, cv::CC_STAT_TOP),
        stats_.at<int>(label, cv::CC_STAT_WIDTH), stats_.at<int>(label, cv::CC_STAT_HEIGHT));
    FlameCandidate candidate;
    measure_blob(*grey, reduced_bbox, threshold, statistics_.median, down, candidate);
    if (candidate.area_px < min_area || candidate.area_px > max_area) continue;
    if (candidate.peak_intensity < params_.min_peak_grey) continue;
    if (candidate.mean_intensity - statistics_.median < params_.min_mean_contrast_grey) continue;
    const double box_area = static_cast<double>(candidate.bbox_px.area());
    const double fill_ratio = candidate.area_px / box_area;
    const double aspect_ratio =
        static_cast<double>(candidate.bbox_px.width) / candidate.bbox_px.height;
    if (fill_ratio < params_.min_fill_ratio) continue;
    if (aspect_ratio < params_.min_aspect_ratio || aspect_ratio > params_.max_aspect_ratio)
      continue;

    const double peak_score = clamp01((candidate.peak_intensity - params_.min_peak_grey) /
                                      (255.0 - params_.min_peak_grey + 1.0));
    const double area_score = clamp01(candidate.area_px / (4.0 * min_area));
    const double fill_score =
        clamp01((fill_ratio - params_.min_fill_ratio) / (0.6 - params_.min_fill_ratio));
    candidate.confidence = (peak_score + area_score + fill_score) / 3.0;
    detection.candidates.push_back(candidate);
  }
  merge_puffs_into_flames(detection.candidates);
  std::sort(detection.candidates.begin(), detection.candidates.end(),
            [](const FlameCandidate& a, const FlameCandidate& b) { return a.area_px > b.area_px; });
}

}  // namespace firetrack::vision
