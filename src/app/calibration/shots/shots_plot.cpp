// The fit drawn for a person: the compensation each shot needed (dots) and
// the fitted eq 9 curve (line) against the line-of-sight theta2, so that a
// bad shot or a poorly placed breakpoint shows at a glance.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "firetrack/app/calibration/compensation_messages.hpp"
#include "firetrack/app/calibration/shots_fit.hpp"
#include "firetrack/geometry/compensation.hpp"

namespace firetrack::app::calibration {

namespace {

struct Axis {
  double low = 0.0;
  double high = 1.0;
  double step = 1.0;
};

// Round tick spacing (1, 2 or 5 times a power of ten), about six ticks.
Axis nice_axis(double low, double high) {
  if (!(high > low)) {
    low -= 1.0;
    high += 1.0;
  }
  const double raw_step = (high - low) / 6.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw_step)));
  double step = magnitude;
  for (double factor : {1.0, 2.0, 5.0, 10.0}) {
    step = factor * magnitude;
    if (step >= raw_step) break;
  }
  return {std::floor(low / step) * step, std::ceil(high / step) * step, step};
}

// A polyline drawn in dashes: on for dash_px, off for gap_px, along its length.
void dashed_polyline(cv::Mat& canvas, const std::vector<cv::Point>& points,
                     const cv::Scalar& colour, int thickness, double dash_px = 12.0,
                     double gap_px = 8.0) {
  double along_px = 0.0;  // into the current dash-and-gap period
  for (std::size_t i = 1; i < points.size(); ++i) {
    const cv::Point2d from = points[i - 1];
    const cv::Point2d to = points[i];
    const double length_px = std::hypot(to.x - from.x, to.y - from.y);
    double done_px = 0.0;
    while (done_px < length_px) {
      const bool on = along_px < dash_px;
      const double left_px = (on ? dash_px : dash_px + gap_px) - along_px;
      const double step_px = std::min(left_px, length_px - done_px);
      if (on) {
        const cv::Point2d a = from + (to - from) * (done_px / length_px);
        const cv::Point2d b = from + (to - from) * ((done_px + step_px) / length_px);
        cv::line(canvas,
                 cv::Point(static_cast<int>(std::lround(a.x)), static_cast<int>(std::lround(a.y))),
                 cv::Point(static_cast<int>(std::lround(b.x)), static_cast<int>(std::lround(b.y))),
                 colour, thickness, cv::LINE_AA);
      }
      done_px += step_px;
      along_px = std::fmod(along_px + step_px, dash_px + gap_px);
    }
  }
}

std::string tick_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", std::abs(value) < 1e-9 ? 0.0 : value);
  return buffer;
}

}  // namespace

Expected<bool, std::string> write_fit_plot(const ShotsFitResult& fit,
                                           const std::filesystem::path& png_path, int width_px,
                                           int height_px) {
  if (width_px < 200 || height_px < 150 || width_px > 10000 || height_px > 10000) {
    return unexpected(std::string("plot size must be 200x150 to 10000x10000 pixels"));
  }
  if (fit.shots.empty()) return unexpected(std::string("nothing to plot"));
  const auto compensation =
      geometry::ElevationCompensation::create(fit.breakpoints_deg, fit.slopes);
  if (!compensation) return unexpected(describe(compensation.error()));

  double x_low = fit.breakpoints_deg.front();
  double x_high = std::max(fit.breakpoints_deg.back(), fit.coverage.radius_line_of_sight_deg);
  double lowest_shot_deg = fit.shots.front().line_of_sight_deg;
  double highest_shot_deg = lowest_shot_deg;
  for (const ShotResidual& shot : fit.shots) {
    lowest_shot_deg = std::min(lowest_shot_deg, shot.line_of_sight_deg);
    highest_shot_deg = std::max(highest_shot_deg, shot.line_of_sight_deg);
  }
  x_low = std::min(x_low, lowest_shot_deg);
  x_high = std::max(x_high, highest_shot_deg);
  const Axis x_axis = nice_axis(x_low, x_high);
  double y_low = 0.0;
  double y_high = 0.0;
  for (const ShotResidual& shot : fit.shots) {
    y_low = std::min(y_low, shot.observed_compensation_deg);
    y_high = std::max(y_high, shot.observed_compensation_deg);
  }
  const int curve_samples = 400;
  for (int i = 0; i <= curve_samples; ++i) {
    const double x = x_axis.low + (x_axis.high - x_axis.low) * i / curve_samples;
    const double y = compensation->compensation_deg(x);
    y_low = std::min(y_low, y);
    y_high = std::max(y_high, y);
  }
  const Axis y_axis = nice_axis(y_low, y_high);

  cv::Mat canvas(height_px, width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 80;
  const int right = width_px - 20;
  const int top = 30;
  const int bottom = height_px - 60;
  auto to_pixel = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(
                         left + (x - x_axis.low) / (x_axis.high - x_axis.low) * (right - left))),
                     static_cast<int>(std::lround(
                         bottom - (y - y_axis.low) / (y_axis.high - y_axis.low) * (bottom - top))));
  };
  const cv::Scalar black(0, 0, 0);
  const cv::Scalar grey(200, 200, 200);
  const int font = cv::FONT_HERSHEY_SIMPLEX;

  // Breakpoints as light verticals: where the slope may change.
  for (double breakpoint : fit.breakpoints_deg) {
    cv::line(canvas, to_pixel(breakpoint, y_axis.low), to_pixel(breakpoint, y_axis.high), grey, 1);
  }
  cv::rectangle(canvas, cv::Point(left, top), cv::Point(right, bottom), black, 1);
  for (double x = x_axis.low; x <= x_axis.high + x_axis.step * 1e-6; x += x_axis.step) {
    const cv::Point at = to_pixel(x, y_axis.low);
    cv::line(canvas, at, at + cv::Point(0, 6), black, 1);
    cv::putText(canvas, tick_text(x), at + cv::Point(-10, 22), font, 0.45, black, 1, cv::LINE_AA);
  }
  for (double y = y_axis.low; y <= y_axis.high + y_axis.step * 1e-6; y += y_axis.step) {
    const cv::Point at = to_pixel(x_axis.low, y);
    cv::line(canvas, at, at - cv::Point(6, 0), black, 1);
    cv::putText(canvas, tick_text(y), at + cv::Point(-50, 5), font, 0.45, black, 1, cv::LINE_AA);
  }
  cv::putText(canvas, "line-of-sight theta2 (deg)",
              cv::Point((left + right) / 2 - 110, height_px - 15), font, 0.55, black, 1,
              cv::LINE_AA);
  cv::putText(canvas, "delta theta2 (deg)", cv::Point(8, top - 10), font, 0.55, black, 1,
              cv::LINE_AA);

  // The monitoring radius's line of sight, the farthest a fire is aimed at.
  if (fit.coverage.radius_line_of_sight_deg > 0.0) {
    const double radius_deg = fit.coverage.radius_line_of_sight_deg;
    const cv::Scalar orange(0, 140, 255);
    cv::line(canvas, to_pixel(radius_deg, y_axis.low), to_pixel(radius_deg, y_axis.high), orange,
             1);
    cv::putText(canvas, "radius", to_pixel(radius_deg, y_axis.low) + cv::Point(-54, -8), font, 0.45,
                orange, 1, cv::LINE_AA);
  }
  // The curve solid where shots cover it, dashed where it is extrapolated:
  // below the lowest shot and above the highest.
  const cv::Scalar curve_colour(200, 80, 0);
  auto curve_between = [&](double from_deg, double to_deg) {
    std::vector<cv::Point> curve;
    if (!(to_deg > from_deg)) return curve;
    for (int i = 0; i <= curve_samples; ++i) {
      const double x = from_deg + (to_deg - from_deg) * i / curve_samples;
      curve.push_back(to_pixel(x, compensation->compensation_deg(x)));
    }
    return curve;
  };
  dashed_polyline(canvas, curve_between(x_axis.low, lowest_shot_deg), curve_colour, 2);
  cv::polylines(canvas, curve_between(lowest_shot_deg, highest_shot_deg), false, curve_colour, 2,
                cv::LINE_AA);
  dashed_polyline(canvas, curve_between(highest_shot_deg, x_axis.high), curve_colour, 2);
  for (const ShotResidual& shot : fit.shots) {
    cv::circle(canvas, to_pixel(shot.line_of_sight_deg, shot.observed_compensation_deg), 4,
               cv::Scalar(0, 0, 220), cv::FILLED, cv::LINE_AA);
  }
  char legend[128];
  std::snprintf(legend, sizeof legend,
                "%zu shots (dots), fit (line; dashed: extrapolated), rms %.3f deg / %.3f m",
                fit.shots.size(), fit.rms_residual_deg, fit.rms_residual_m);
  cv::putText(canvas, legend, cv::Point(left + 10, top + 20), font, 0.5, black, 1, cv::LINE_AA);

  try {
    if (!cv::imwrite(png_path.string(), canvas)) {
      return unexpected("cannot write the plot to " + png_path.string());
    }
  } catch (const cv::Exception& error) {
    return unexpected("cannot write the plot to " + png_path.string() + ": " + error.what());
  }
  return true;
}

}  // namespace firetrack::app::calibration
