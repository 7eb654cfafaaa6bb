#include "firetrack/harness/incident_pictures.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <system_error>

namespace firetrack::harness {
namespace {

// Colours (BGR): the truth in green, what the controller saw in magenta,
// fires in orange, so that each picture reads the same way.
const cv::Scalar kTruth(60, 200, 60);
const cv::Scalar kSeen(200, 60, 220);
const cv::Scalar kFire(0, 140, 255);
const cv::Scalar kNozzle(0, 220, 255);
const cv::Scalar kText(20, 20, 20);
const cv::Scalar kPaper(250, 250, 250);

constexpr int kPlotPx = 800;
constexpr int kHeaderPx = 70;
constexpr int kMarginPx = 30;

cv::Point pixel(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

// Early landings blue, late ones red.
cv::Scalar time_colour(double share) {
  share = std::clamp(share, 0.0, 1.0);
  return {255.0 * (1.0 - share), 80.0, 255.0 * share};
}

void put_text(cv::Mat& image, const std::string& text, cv::Point at, double scale = 0.5,
              const cv::Scalar& colour = kText) {
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

// The ground area the plot shows: the fires and every landing, with a margin.
struct PlotFrame {
  Eigen::Vector2d min_m = Eigen::Vector2d::Zero();
  double scale_px_per_m = 1.0;

  cv::Point to_px(const Eigen::Vector2d& ground_m) const {
    const double u = kMarginPx + (ground_m.x() - min_m.x()) * scale_px_per_m;
    const double v = kHeaderPx + kPlotPx - kMarginPx - (ground_m.y() - min_m.y()) * scale_px_per_m;
    return pixel({u, v});
  }
};

PlotFrame plot_frame(const std::vector<PictureFire>& fires,
                     const std::vector<PictureSample>& samples) {
  Eigen::Vector2d low = Eigen::Vector2d::Constant(1e300);
  Eigen::Vector2d high = Eigen::Vector2d::Constant(-1e300);
  auto include = [&](const Eigen::Vector2d& p, double pad_m) {
    low = low.cwiseMin(p - Eigen::Vector2d::Constant(pad_m));
    high = high.cwiseMax(p + Eigen::Vector2d::Constant(pad_m));
  };
  for (const PictureFire& fire : fires) include(fire.truth_m, fire.diameter_m);
  for (const PictureSample& sample : samples) {
    if (sample.landing_truth_m) include(*sample.landing_truth_m, sample.splash_radius_m);
  }
  if (fires.empty() && samples.empty()) include(Eigen::Vector2d::Zero(), 5.0);
  if (low.x() > high.x()) include(Eigen::Vector2d::Zero(), 5.0);
  const Eigen::Vector2d centre = 0.5 * (low + high);
  const double extent_m = std::max({high.x() - low.x(), high.y() - low.y(), 3.0}) * 1.15;
  PlotFrame frame;
  frame.min_m = centre - Eigen::Vector2d::Constant(0.5 * extent_m);
  frame.scale_px_per_m = (kPlotPx - 2 * kMarginPx) / extent_m;
  return frame;
}

void draw_grid(cv::Mat& image, const PlotFrame& frame) {
  const double span_m = (kPlotPx - 2 * kMarginPx) / frame.scale_px_per_m;
  double step_m = 0.5;
  for (double candidate : {0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0}) {
    step_m = candidate;
    if (candidate * frame.scale_px_per_m >= 70.0) break;
  }
  const cv::Scalar grid(225, 225, 225);
  const double first_x = std::ceil(frame.min_m.x() / step_m) * step_m;
  const double first_y = std::ceil(frame.min_m.y() / step_m) * step_m;
  for (double x = first_x; x <= frame.min_m.x() + span_m; x += step_m) {
    const cv::Point top = frame.to_px({x, frame.min_m.y() + span_m});
    const cv::Point bottom = frame.to_px({x, frame.min_m.y()});
    cv::line(image, top, bottom, grid, 1);
    put_text(image, cv::format("%.1f", x), bottom + cv::Point(2, 14), 0.35);
  }
  for (double y = first_y; y <= frame.min_m.y() + span_m; y += step_m) {
    const cv::Point left = frame.to_px({frame.min_m.x(), y});
    const cv::Point right = frame.to_px({frame.min_m.x() + span_m, y});
    cv::line(image, left, right, grid, 1);
    put_text(image, cv::format("%.1f", y), left + cv::Point(-28, -2), 0.35);
  }
}

}  // namespace

IncidentPictures::IncidentPictures(std::filesystem::path dir) : dir_(std::move(dir)) {
  std::error_code error;
  std::filesystem::create_directories(dir_, error);
  if (error || !std::filesystem::is_directory(dir_)) {
    throw std::runtime_error("--record: cannot create the folder " + dir_.string() +
                             (error ? ": " + error.message() : ""));
  }
}

void IncidentPictures::add_sample(const PictureSample& sample) { samples_.push_back(sample); }

void IncidentPictures::write_png(const std::filesystem::path& path, const cv::Mat& image) {
  bool written = false;
  try {
    written = cv::imwrite(path.string(), image);
  } catch (const cv::Exception& error) {
    throw std::runtime_error("--record: cannot write " + path.string() + ": " + error.what());
  }
  if (!written) throw std::runtime_error("--record: cannot write " + path.string());
  written_.push_back(path);
}

void IncidentPictures::save_frame(const std::string& name, const std::string& caption,
                                  const cv::Mat& frame, const FrameMarks& marks) {
  if (frame.empty()) return;
  // Enlarged so that a splash a few pixels wide can be seen.
  const double zoom = std::max(1.0, std::round(1280.0 / frame.cols));
  cv::Mat colour;
  if (frame.channels() == 1) {
    cv::cvtColor(frame, colour, cv::COLOR_GRAY2BGR);
  } else {
    colour = frame.clone();
  }
  cv::Mat large;
  cv::resize(colour, large, {}, zoom, zoom, cv::INTER_NEAREST);
  auto at = [zoom](const cv::Point2d& p) { return pixel((p + cv::Point2d(0.5, 0.5)) * zoom); };

  for (const FrameMarks::Circle& fire : marks.fires_truth) {
    cv::circle(large, at(fire.centre_px), std::max(6, static_cast<int>(fire.radius_px * zoom)),
               kTruth, 2, cv::LINE_AA);
  }
  if (marks.landing_truth) {
    cv::circle(large, at(marks.landing_truth->centre_px),
               std::max(4, static_cast<int>(marks.landing_truth->radius_px * zoom)), kTruth, 1,
               cv::LINE_AA);
    cv::drawMarker(large, at(marks.landing_truth->centre_px), kTruth, cv::MARKER_CROSS, 14, 2);
  }
  for (const cv::Rect& flame : marks.flames_seen) {
    cv::rectangle(large, at(flame.tl()), at(flame.br()), kSeen, 2);
  }
  for (const cv::Point2d& point : marks.jet_seen) cv::circle(large, at(point), 1, kSeen, -1);
  if (marks.landing_seen) {
    cv::drawMarker(large, at(*marks.landing_seen), kSeen, cv::MARKER_TILTED_CROSS, 16, 2);
  }
  if (marks.nozzle_expected) {
    cv::drawMarker(large, at(*marks.nozzle_expected), kNozzle, cv::MARKER_TRIANGLE_UP, 16, 2);
  }
  cv::Mat page(large.rows + 50, large.cols, CV_8UC3, kPaper);
  large.copyTo(page(cv::Rect(0, 50, large.cols, large.rows)));
  put_text(page, caption, {10, 20}, 0.55);
  put_text(page,
           "green: truth (fire, landing and splash)   magenta: what the controller detected   "
           "yellow: where it expects the jet to enter",
           {10, 42}, 0.45);
  write_png(dir_ / (name + ".png"), page);
}

std::vector<std::filesystem::path> IncidentPictures::finish(const std::vector<PictureFire>& fires,
                                                            const std::string& title) {
  cv::Mat image(kHeaderPx + kPlotPx, kPlotPx, CV_8UC3, kPaper);
  const PlotFrame frame = plot_frame(fires, samples_);
  draw_grid(image, frame);
  const double scale = frame.scale_px_per_m;

  for (const PictureFire& fire : fires) {
    const int radius = std::max(3, static_cast<int>(0.5 * fire.diameter_m * scale));
    if (fire.burning_at_end) {
      cv::circle(image, frame.to_px(fire.truth_m), radius, kFire, -1, cv::LINE_AA);
    } else {
      cv::circle(image, frame.to_px(fire.truth_m), radius, kFire, 2, cv::LINE_AA);
    }
  }
  double first_s = 0.0;
  double last_s = 1.0;
  bool any = false;
  for (const PictureSample& sample : samples_) {
    if (!sample.landing_truth_m) continue;
    if (!any) first_s = sample.t_s;
    last_s = sample.t_s;
    any = true;
  }
  const double span_s = std::max(last_s - first_s, 1e-6);
  const PictureSample* last_landing = nullptr;
  for (const PictureSample& sample : samples_) {
    if (sample.landing_seen_m) {
      cv::drawMarker(image, frame.to_px(*sample.landing_seen_m), kSeen, cv::MARKER_TILTED_CROSS, 5,
                     1);
    }
    if (!sample.landing_truth_m) continue;
    cv::circle(image, frame.to_px(*sample.landing_truth_m), 3,
               time_colour((sample.t_s - first_s) / span_s), -1, cv::LINE_AA);
    last_landing = &sample;
  }
  if (last_landing) {
    cv::circle(image, frame.to_px(*last_landing->landing_truth_m),
               std::max(2, static_cast<int>(last_landing->splash_radius_m * scale)),
               time_colour(1.0), 1, cv::LINE_AA);
  }
  for (const PictureFire& fire : fires) {
    if (fire.estimate_m) {
      cv::drawMarker(image, frame.to_px(*fire.estimate_m), kSeen, cv::MARKER_DIAMOND, 14, 2);
    }
  }
  put_text(image, title, {10, 22}, 0.55);
  put_text(image,
           cv::format("orange: fire (filled while burning at the end)   dots: where the water "
                      "landed, blue at %.1f s to red at %.1f s",
                      first_s, last_s),
           {10, 44}, 0.42);
  put_text(image,
           "magenta: the controller's fire estimate (diamond) and landing points (x); ring: the "
           "last splash; metres",
           {10, 62}, 0.42);
  write_png(dir_ / "topdown.png", image);
  return written_;
}

}  // namespace firetrack::harness
