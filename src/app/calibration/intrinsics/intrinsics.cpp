#include "firetrack/app/calibration/intrinsics.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <sstream>

#include "firetrack/common/statistics.hpp"
#include "photo_check.hpp"

namespace firetrack::app::calibration {

namespace {

// The size most photos share (the first seen on a tie): the odd ones out are
// the photos to name, not the majority.
cv::Size common_size(const std::vector<NamedImage>& images) {
  std::vector<std::pair<cv::Size, int>> counts;
  for (const auto& image : images) {
    if (image.image.empty()) continue;
    const cv::Size size = image.image.size();
    auto found = std::find_if(counts.begin(), counts.end(),
                              [&](const auto& entry) { return entry.first == size; });
    if (found == counts.end()) {
      counts.emplace_back(size, 1);
    } else {
      ++found->second;
    }
  }
  cv::Size best;
  int best_count = 0;
  for (const auto& [size, count] : counts) {
    if (count > best_count) {
      best = size;
      best_count = count;
    }
  }
  return best;
}

std::vector<cv::Point3f> board_points(const ChessboardSpec& board) {
  std::vector<cv::Point3f> points;
  for (int row = 0; row < board.inner_rows; ++row) {
    for (int column = 0; column < board.inner_columns; ++column) {
      points.emplace_back(static_cast<float>(column * board.square_m),
                          static_cast<float>(row * board.square_m), 0.0f);
    }
  }
  return points;
}

void check_options(const IntrinsicsOptions& options) {
  const auto& board = options.board;
  if (board.inner_columns < 2 || board.inner_rows < 2) {
    throw IntrinsicsError("the board needs at least 2x2 inner corners, got " +
                          std::to_string(board.inner_columns) + "x" +
                          std::to_string(board.inner_rows));
  }
  // A square board's detection is ambiguous by a quarter turn.
  if (board.inner_columns == board.inner_rows) {
    throw IntrinsicsError("the board's inner corners must differ in number across and down (got " +
                          std::to_string(board.inner_columns) + "x" +
                          std::to_string(board.inner_rows) +
                          "): a square board has no orientation");
  }
  if (!(board.square_m > 0.0) || !std::isfinite(board.square_m)) {
    throw IntrinsicsError("the square size must be a positive length in metres, got " +
                          fixed_text(board.square_m, 6));
  }
  if (options.min_images < 3) {
    throw IntrinsicsError("at least 3 photos are needed for a calibration");
  }
}

}  // namespace

IntrinsicsResult calibrate_intrinsics(const std::vector<NamedImage>& images,
                                      const IntrinsicsOptions& options,
                                      const IntrinsicsProgress& progress) {
  check_options(options);
  if (images.empty()) throw IntrinsicsError("no photos given");

  IntrinsicsResult result;
  const cv::Size size = common_size(images);
  const std::vector<cv::Point3f> board = board_points(options.board);
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<std::size_t> used_index;  // into result.images
  for (const auto& image : images) {
    std::vector<cv::Point2f> corners;
    ImageReport report = judge_photo(image, size, options, corners);
    if (progress) progress(report);
    if (report.verdict == ImageVerdict::used) {
      image_points.push_back(std::move(corners));
      used_index.push_back(result.images.size());
    }
    result.images.push_back(std::move(report));
  }

  if (static_cast<int>(image_points.size()) < options.min_images) {
    std::ostringstream message;
    message << "only " << image_points.size() << " of " << images.size()
            << " photos are usable, at least " << options.min_images << " are needed";
    for (const auto& report : result.images) {
      if (report.verdict != ImageVerdict::used)
        message << "\n  " << report.name << ": " << report.reason;
    }
    throw IntrinsicsError(message.str());
  }

  const std::vector<std::vector<cv::Point3f>> object_points(image_points.size(), board);
  cv::Mat camera_matrix;
  cv::Mat distortion;
  std::vector<cv::Mat> rotations;
  std::vector<cv::Mat> translations;
  try {
    result.rms_px = cv::calibrateCamera(
        object_points, image_points, size, camera_matrix, distortion, rotations, translations,
        options.fit_k3 ? 0 : cv::CALIB_FIX_K3,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
  } catch (const cv::Exception& error) {
    // Degenerate sets (every photo the same pose) fail inside OpenCV.
    throw IntrinsicsError("the calibration failed (photos too alike?): " + error.msg);
  }
  result.width_px = size.width;
  result.height_px = size.height;
  result.fx_px = camera_matrix.at<double>(0, 0);
  result.fy_px = camera_matrix.at<double>(1, 1);
  result.cx_px = camera_matrix.at<double>(0, 2);
  result.cy_px = camera_matrix.at<double>(1, 2);
  for (int i = 0; i < 5; ++i)
    result.distortion[static_cast<std::size_t>(i)] = distortion.at<double>(i);

  std::vector<double> per_image_px;
  for (std::size_t i = 0; i < image_points.size(); ++i) {
    std::vector<cv::Point2f> projected;
    cv::projectPoints(board, rotations[i], translations[i], camera_matrix, distortion, projected);
    double sum_squared = 0.0;
    for (std::size_t k = 0; k < projected.size(); ++k) {
      const cv::Point2f error = projected[k] - image_points[i][k];
      sum_squared += static_cast<double>(error.dot(error));
    }
    const double rms = std::sqrt(sum_squared / static_cast<double>(projected.size()));
    per_image_px.push_back(rms);
    result.images[used_index[i]].reprojection_rms_px = rms;
  }
  const double threshold_px = std::max(options.outlier_factor * median(per_image_px).value_or(0.0),
                                       options.outlier_floor_px);
  for (std::size_t i = 0; i < per_image_px.size(); ++i) {
    result.images[used_index[i]].outlier = per_image_px[i] > threshold_px;
  }
  return result;
}

}  // namespace firetrack::app::calibration
