#include "photo_check.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace firetrack::app::calibration {

namespace {

std::string size_text(const cv::Size& size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

// The detector wants 8-bit grey; photos given in memory may be colour or 16-bit.
cv::Mat grey_of(const cv::Mat& image) {
  cv::Mat grey = image;
  if (grey.channels() != 1) {
    cv::cvtColor(grey, grey, grey.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  }
  if (grey.depth() == CV_16U) {
    grey.convertTo(grey, CV_8U, 1.0 / 256.0);
  } else if (grey.depth() != CV_8U) {
    cv::normalize(grey, grey, 0, 255, cv::NORM_MINMAX, CV_8U);
  }
  return grey;
}

// cornerSubPix's half window: at most a third of the smallest corner
// spacing, or it wanders to the neighbouring corner on small boards.
int refinement_half_window_px(const std::vector<cv::Point2f>& corners, int columns) {
  double spacing_px = 1e9;
  for (std::size_t i = 1; i < corners.size(); ++i) {
    if (static_cast<int>(i) % columns == 0) continue;  // a row's first corner
    spacing_px = std::min(spacing_px, static_cast<double>(cv::norm(corners[i] - corners[i - 1])));
  }
  return std::clamp(static_cast<int>(spacing_px / 3.0), 2, 5);
}

}  // namespace

std::string fixed_text(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

double laplacian_variance(const cv::Mat& grey, const cv::Rect& region) {
  const cv::Rect whole(0, 0, grey.cols, grey.rows);
  const cv::Rect area = region.area() > 0 ? (region & whole) : whole;
  cv::Mat laplacian;
  cv::Laplacian(grey(area), laplacian, CV_64F);
  cv::Scalar mean;
  cv::Scalar deviation;
  cv::meanStdDev(laplacian, mean, deviation);
  return deviation[0] * deviation[0];
}

// Judges one photo; fills `corners` where it is usable.
ImageReport judge_photo(const NamedImage& input, const cv::Size& expected_size,
                        const IntrinsicsOptions& options, std::vector<cv::Point2f>& corners) {
  ImageReport report;
  report.name = input.name;
  if (input.image.empty()) {
    report.verdict = ImageVerdict::unreadable;
    report.reason = "unreadable: not an image OpenCV can decode";
    return report;
  }
  if (input.image.size() != expected_size) {
    report.verdict = ImageVerdict::wrong_size;
    report.reason = "wrong size: " + size_text(input.image.size()) + ", the other photos are " +
                    size_text(expected_size);
    return report;
  }
  const cv::Mat grey = grey_of(input.image);
  const cv::Size pattern(options.board.inner_columns, options.board.inner_rows);
  const bool found = cv::findChessboardCorners(
      grey, pattern, corners,
      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK);
  // Sharpness over the board where it was found: over the whole photo a
  // small board in a plain scene would read as blurred.
  const cv::Rect region = found ? cv::boundingRect(corners) : cv::Rect();
  report.sharpness = laplacian_variance(grey, region);
  const bool blurred = *report.sharpness < options.min_sharpness;
  const std::string blur_text = "blurred: Laplacian variance " + fixed_text(*report.sharpness, 1) +
                                " below " + fixed_text(options.min_sharpness, 1);
  if (!found) {
    // Without the board, blur over the whole photo is only a hint: a plain
    // wall reads as blurred too.
    report.verdict = ImageVerdict::board_not_found;
    report.reason = "board not found (" + std::to_string(pattern.width) + "x" +
                    std::to_string(pattern.height) + " inner corners)" +
                    (blurred ? "; the photo may be " + blur_text : "");
    corners.clear();
    return report;
  }
  if (blurred) {
    report.verdict = ImageVerdict::blurred;
    report.reason = blur_text;
    corners.clear();
    return report;
  }
  const int half_window_px = refinement_half_window_px(corners, pattern.width);
  cv::cornerSubPix(grey, corners, cv::Size(half_window_px, half_window_px), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 40, 0.001));
  return report;
}

std::string_view describe(ImageVerdict verdict) {
  switch (verdict) {
    case ImageVerdict::used:
      return "used";
    case ImageVerdict::unreadable:
      return "unreadable";
    case ImageVerdict::wrong_size:
      return "wrong_size";
    case ImageVerdict::board_not_found:
      return "board_not_found";
    case ImageVerdict::blurred:
      return "blurred";
  }
  return "unknown";
}

}  // namespace firetrack::app::calibration
