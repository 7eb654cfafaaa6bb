// Hot bodies with their true pixel coverage (drawing.hpp, rasterise_ir_body):
// far small fires fill a pixel only in part, and the optics spread them.

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "firetrack/synthetic/drawing.hpp"

namespace firetrack::synthetic::drawing {
namespace {

// How much finer than the image a body of this extent is drawn: fine for
// the few pixels of a far fire, at the image's own pixels once it is large
// (its edges are then a small part of it).
int supersampling(double extent_px) {
  if (extent_px < 16.0) return 4;
  if (extent_px < 48.0) return 2;
  return 1;
}

}  // namespace

IrBodyField rasterise_ir_body(cv::Size image, const std::vector<cv::Point2d>& polygon_px,
                              double polygon_level, const std::vector<ImageDisc>& discs,
                              double psf_sigma_px) {
  IrBodyField out;
  double min_x = 1e18;
  double min_y = 1e18;
  double max_x = -1e18;
  double max_y = -1e18;
  for (const cv::Point2d& p : polygon_px) {
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
  for (const ImageDisc& disc : discs) {
    const double r = std::max(disc.radius_px, 0.0);
    min_x = std::min(min_x, disc.centre_px.x - r);
    max_x = std::max(max_x, disc.centre_px.x + r);
    min_y = std::min(min_y, disc.centre_px.y - r);
    max_y = std::max(max_y, disc.centre_px.y + r);
  }
  if (!(max_x >= min_x) || !(max_y >= min_y)) return out;
  const double sigma = std::max(psf_sigma_px, 0.0);
  const double margin = 3.0 * sigma + 2.0;
  out.roi = clip_roi(image, cv::Rect2d(min_x - margin, min_y - margin, max_x - min_x + 2.0 * margin,
                                       max_y - min_y + 2.0 * margin));
  if (out.roi.empty()) return out;

  const int k = supersampling(std::max(max_x - min_x, max_y - min_y));
  const cv::Size fine(out.roi.width * k, out.roi.height * k);
  cv::Mat field(fine, CV_32F, cv::Scalar(0.0));
  // A fine pixel's centre (i + 0.5) / k in roi pixels. Image coordinates
  // put a pixel's centre on its integer index (the camera model's
  // convention: cx = (width - 1) / 2 is the middle of the image), so pixel
  // j covers [j - 0.5, j + 0.5).
  auto fine_of = [&](const cv::Point2d& p) {
    return cv::Point2d((p.x + 0.5 - out.roi.x) * k, (p.y + 0.5 - out.roi.y) * k);
  };
  if (polygon_px.size() >= 3 && polygon_level > 0.0) {
    constexpr int kShift = 4;
    std::vector<cv::Point> points;
    points.reserve(polygon_px.size());
    for (const cv::Point2d& p : polygon_px) {
      const cv::Point2d f = fine_of(p);
      points.emplace_back(static_cast<int>(std::lround((f.x - 0.5) * (1 << kShift))),
                          static_cast<int>(std::lround((f.y - 0.5) * (1 << kShift))));
    }
    cv::Mat mask(fine, CV_8U, cv::Scalar(0));
    cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{points}, cv::Scalar(255), cv::LINE_AA,
                 kShift);
    mask.convertTo(field, CV_32F, std::clamp(polygon_level, 0.0, 1.0) / 255.0);
  }
  for (const ImageDisc& disc : discs) {
    const cv::Point2d c = fine_of(disc.centre_px);
    const double r = std::max(disc.radius_px, 0.0) * k;
    const auto level = static_cast<float>(std::clamp(disc.level, 0.0, 1.0));
    if (level <= 0.0F) continue;
    const int y0 = std::max(0, static_cast<int>(std::floor(c.y - r - 1.0)));
    const int y1 = std::min(fine.height - 1, static_cast<int>(std::ceil(c.y + r + 1.0)));
    const int x0 = std::max(0, static_cast<int>(std::floor(c.x - r - 1.0)));
    const int x1 = std::min(fine.width - 1, static_cast<int>(std::ceil(c.x + r + 1.0)));
    for (int y = y0; y <= y1; ++y) {
      auto* row = field.ptr<float>(y);
      const double dy = y + 0.5 - c.y;
      for (int x = x0; x <= x1; ++x) {
        const double dx = x + 0.5 - c.x;
        // Coverage of a fine pixel by the disc's edge, linear over one fine pixel.
        const double cover = std::clamp(r - std::sqrt(dx * dx + dy * dy) + 0.5, 0.0, 1.0);
        row[x] = std::max(row[x], static_cast<float>(cover) * level);
      }
    }
  }
  if (k > 1) {
    cv::resize(field, out.intensity, out.roi.size(), 0.0, 0.0, cv::INTER_AREA);
  } else {
    out.intensity = field;
  }
  if (sigma > 0.0) {
    cv::GaussianBlur(out.intensity, out.intensity, cv::Size(0, 0), sigma, sigma,
                     cv::BORDER_CONSTANT);
  }
  return out;
}

}  // namespace firetrack::synthetic::drawing
