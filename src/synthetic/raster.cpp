// Sub-pixel rasterising into small masks and compositing onto 8-bit frames.

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "firetrack/synthetic/drawing.hpp"

namespace firetrack::synthetic::drawing {
namespace {

constexpr int kShift = 4;  // fixed-point bits of the drawing coordinates
constexpr double kScale = 1 << kShift;

}  // namespace

cv::Rect clip_roi(cv::Size size, const cv::Rect2d& want) {
  const int x0 = std::max(0, static_cast<int>(std::floor(want.x)));
  const int y0 = std::max(0, static_cast<int>(std::floor(want.y)));
  const int x1 = std::min(size.width, static_cast<int>(std::ceil(want.x + want.width)));
  const int y1 = std::min(size.height, static_cast<int>(std::ceil(want.y + want.height)));
  if (x1 <= x0 || y1 <= y0) {
    return {};
  }
  return {x0, y0, x1 - x0, y1 - y0};
}

Canvas sun_glare_shape(const cv::Rect& roi, cv::Point2d centre, double size_px, cv::RNG& rng) {
  Canvas patch(roi);
  const double angle = rng.uniform(-30.0, 30.0);
  patch.ellipse(centre, {0.5 * size_px, 0.3 * size_px}, angle);
  // One draw per statement, so that every compiler draws in the same order.
  const double offset_y = rng.uniform(-0.1, 0.1) * size_px;
  const double offset_x = rng.uniform(-0.2, 0.2) * size_px;
  patch.ellipse(centre + cv::Point2d(offset_x, offset_y), {0.28 * size_px, 0.22 * size_px},
                angle + 40.0);
  return patch;
}

cv::Rect distractor_roi(cv::Size image, const Distractor& d) {
  const double s = std::max(d.size_px, 4.0);
  cv::Size2d half;
  switch (d.kind) {
    case DistractorKind::sun_glare:
      half = {0.8 * s, 0.8 * s};
      break;
    case DistractorKind::white_shirt:
      half = {0.3 * s, 0.56 * s};
      break;
    case DistractorKind::car:
      half = {0.65 * s, 0.32 * s};
      break;
    case DistractorKind::puddle:
      half = {0.62 * s, 0.28 * s};
      break;
    case DistractorKind::hot_object:
      half = {0.9 * s + 3.0, 0.9 * s + 3.0};
      break;
  }
  const cv::Point2d c = d.centre_px;
  return clip_roi(image, cv::Rect2d(c.x - half.width - 2.0, c.y - half.height - 2.0,
                                    2.0 * half.width + 4.0, 2.0 * half.height + 4.0));
}

Canvas::Canvas(const cv::Rect& roi, int type, cv::Scalar fill)
    : roi_(roi), image_(roi.size(), type, fill) {}

cv::Point Canvas::to_fixed(cv::Point2d p) const {
  return {static_cast<int>(std::lround((p.x - roi_.x) * kScale)),
          static_cast<int>(std::lround((p.y - roi_.y) * kScale))};
}

void Canvas::polygon(const std::vector<cv::Point2d>& points, cv::Scalar value) {
  if (roi_.empty() || points.size() < 3) {
    return;
  }
  std::vector<cv::Point> fixed;
  fixed.reserve(points.size());
  for (const auto& p : points) {
    fixed.push_back(to_fixed(p));
  }
  const cv::Point* data = fixed.data();
  const int count = static_cast<int>(fixed.size());
  cv::fillPoly(image_, &data, &count, 1, value, cv::LINE_AA, kShift);
}

void Canvas::ellipse(cv::Point2d centre, cv::Size2d half_axes, double angle_deg, cv::Scalar value) {
  if (roi_.empty() || half_axes.width <= 0.0 || half_axes.height <= 0.0) {
    return;
  }
  const cv::Size axes(static_cast<int>(std::lround(half_axes.width * kScale)),
                      static_cast<int>(std::lround(half_axes.height * kScale)));
  cv::ellipse(image_, to_fixed(centre), axes, angle_deg, 0.0, 360.0, value, cv::FILLED, cv::LINE_AA,
              kShift);
}

void Canvas::circle(cv::Point2d centre, double radius, cv::Scalar value) {
  if (roi_.empty() || radius <= 0.0) {
    return;
  }
  cv::circle(image_, to_fixed(centre), static_cast<int>(std::lround(radius * kScale)), value,
             cv::FILLED, cv::LINE_AA, kShift);
}

void Canvas::line(cv::Point2d a, cv::Point2d b, double thickness, cv::Scalar value) {
  const cv::Point2d d = b - a;
  const double length = std::hypot(d.x, d.y);
  const double half = thickness / 2.0;
  if (length < 1e-9) {
    circle(a, half, value);
    return;
  }
  const cv::Point2d n(-d.y / length * half, d.x / length * half);
  polygon({a + n, b + n, b - n, a - n}, value);
  circle(a, half, value);
  circle(b, half, value);
}

cv::Mat Canvas::field(double sigma_px) const {
  CV_Assert(image_.channels() == 1);
  cv::Mat out;
  image_.convertTo(out, CV_32F, 1.0 / 255.0);
  soften(out, sigma_px);
  return out;
}

void soften(cv::Mat& field, double sigma_px) {
  if (field.empty() || sigma_px <= 0.05) {
    return;
  }
  if (sigma_px < 1.5) {
    cv::GaussianBlur(field, field, cv::Size(0, 0), sigma_px, sigma_px, cv::BORDER_REPLICATE);
    return;
  }
  // Two box passes of width w have a variance of 2 (w^2 - 1) / 12: O(1) per
  // pixel whatever the width, unlike a Gaussian kernel.
  int width = static_cast<int>(std::lround(std::sqrt(6.0 * sigma_px * sigma_px + 1.0)));
  width |= 1;  // odd, so the blur does not shift
  const cv::Size k(width, width);
  cv::blur(field, field, k, cv::Point(-1, -1), cv::BORDER_REPLICATE);
  cv::blur(field, field, k, cv::Point(-1, -1), cv::BORDER_REPLICATE);
}

void blend_sprite(cv::Mat& frame, const cv::Rect& roi, const cv::Mat& sprite,
                  const cv::Mat& alpha) {
  CV_Assert(frame.type() == CV_8UC3 && sprite.type() == CV_8UC3 && alpha.type() == CV_32F &&
            sprite.size() == roi.size() && alpha.size() == roi.size());
  for (int y = 0; y < roi.height; ++y) {
    auto* p = frame.ptr<std::uint8_t>(roi.y + y) + 3 * roi.x;
    const auto* s = sprite.ptr<std::uint8_t>(y);
    const auto* a = alpha.ptr<float>(y);
    for (int x = 0; x < roi.width; ++x, p += 3, s += 3) {
      const float w = std::min(1.0F, a[x]);
      if (w <= 0.0F) {
        continue;
      }
      for (int c = 0; c < 3; ++c) {
        const auto v = static_cast<float>(p[c]);
        p[c] = cv::saturate_cast<std::uint8_t>(v * (1.0F - w) + static_cast<float>(s[c]));
      }
    }
  }
}

void add_grey(cv::Mat& frame, const cv::Rect& roi, const cv::Mat& field, float amplitude) {
  CV_Assert(frame.type() == CV_8UC1 && field.type() == CV_32F && field.size() == roi.size());
  for (int y = 0; y < roi.height; ++y) {
    auto* p = frame.ptr<std::uint8_t>(roi.y + y) + roi.x;
    const auto* f = field.ptr<float>(y);
    for (int x = 0; x < roi.width; ++x) {
      p[x] = cv::saturate_cast<std::uint8_t>(static_cast<float>(p[x]) + amplitude * f[x]);
    }
  }
}

void blend_colour(cv::Mat& frame, const cv::Rect& roi, const cv::Mat& alpha, cv::Vec3f colour,
                  float opacity) {
  CV_Assert(frame.type() == CV_8UC3 && alpha.type() == CV_32F && alpha.size() == roi.size());
  for (int y = 0; y < roi.height; ++y) {
    auto* p = frame.ptr<std::uint8_t>(roi.y + y) + 3 * roi.x;
    const auto* a = alpha.ptr<float>(y);
    for (int x = 0; x < roi.width; ++x, p += 3) {
      const float w = std::min(1.0F, a[x] * opacity);
      if (w <= 0.0F) {
        continue;
      }
      for (int c = 0; c < 3; ++c) {
        const auto v = static_cast<float>(p[c]);
        p[c] = cv::saturate_cast<std::uint8_t>(v + (colour[c] - v) * w);
      }
    }
  }
}

void blend_two_colours(cv::Mat& frame, const cv::Rect& roi, const cv::Mat& alpha,
                       const cv::Mat& mix, cv::Vec3f outer, cv::Vec3f inner) {
  CV_Assert(frame.type() == CV_8UC3 && alpha.type() == CV_32F && mix.type() == CV_32F &&
            alpha.size() == roi.size() && mix.size() == roi.size());
  for (int y = 0; y < roi.height; ++y) {
    auto* p = frame.ptr<std::uint8_t>(roi.y + y) + 3 * roi.x;
    const auto* a = alpha.ptr<float>(y);
    const auto* m = mix.ptr<float>(y);
    for (int x = 0; x < roi.width; ++x, p += 3) {
      const float w = std::min(1.0F, a[x]);
      if (w <= 0.0F) {
        continue;
      }
      const float k = std::clamp(m[x], 0.0F, 1.0F);
      for (int c = 0; c < 3; ++c) {
        const auto v = static_cast<float>(p[c]);
        const float target = outer[c] + (inner[c] - outer[c]) * k;
        p[c] = cv::saturate_cast<std::uint8_t>(v + (target - v) * w);
      }
    }
  }
}

}  // namespace firetrack::synthetic::drawing
