#include "landing_trace.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace firetrack::vision::detail {

namespace {

// Values within this of the maximum belong to a flat top's run.
constexpr double kRunTolerance = 6.0;

}  // namespace

TracePlan plan_trace(const cv::Point2d& nozzle_px, const cv::Point2d& centroid_px,
                     cv::Size frame_size, int half_window, int band_half_width,
                     const LandingDetectorParams& params) {
  TracePlan plan;
  const cv::Point2d direction = centroid_px - nozzle_px;
  plan.by_rows = std::abs(direction.y) >= std::abs(direction.x);
  plan.step = (plan.by_rows ? direction.y : direction.x) >= 0.0 ? 1 : -1;
  plan.scan_size = plan.by_rows ? frame_size.height : frame_size.width;
  plan.cross_size = plan.by_rows ? frame_size.width : frame_size.height;
  plan.half_window = half_window;
  plan.band_half_width = band_half_width;
  plan.max_gap_steps =
      std::max(3, static_cast<int>(std::lround(params.max_gap_fraction * plan.scan_size)));
  plan.along = params.along_average_px;
  plan.start_scan =
      std::clamp(static_cast<int>(std::lround(plan.by_rows ? nozzle_px.y : nozzle_px.x)), 0,
                 plan.scan_size - 1);
  plan.start_cross =
      std::clamp(plan.by_rows ? nozzle_px.x : nozzle_px.y, 0.0, plan.cross_size - 1.0);
  return plan;
}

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

double chromatic_aberration(const PatchColour& m, const PatchColour& n) {
  return std::abs(m.red - n.red) + std::abs(m.green - n.green) + std::abs(m.blue - n.blue);
}

double termination_t1(const PatchColour& later, const PatchColour& earlier) {
  return std::abs(later.grey - earlier.grey) + chromatic_aberration(later, earlier);
}

TracePoint maximum_grey_point(const cv::Mat& grey, const TracePlan& plan, int scan,
                              double previous_cross, std::vector<double>& window_grey) {
  const int centre = static_cast<int>(std::lround(previous_cross));
  const int low = std::max(0, centre - plan.half_window);
  const int high = std::min(plan.cross_size - 1, centre + plan.half_window);
  const int count = high - low + 1;
  // Sized for the frame before the trace; this only guards a plan wider
  // than that.
  if (window_grey.size() < static_cast<std::size_t>(count)) {
    window_grey.resize(static_cast<std::size_t>(count));
  }
  double* const values = window_grey.data();
  const int half_along = plan.along / 2;
  double best = -1.0;
  int best_index = 0;
  for (int index = 0; index < count; ++index) {
    double sum = 0.0;
    int samples = 0;
    for (int a = -half_along; a <= half_along; ++a) {
      const int s = scan + a;
      if (s < 0 || s >= plan.scan_size) continue;
      sum += grey.at<std::uint8_t>(to_image(plan.by_rows, s, low + index));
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
  TracePoint point;
  point.cross = low + 0.5 * (run_start + run_end);
  point.peak_grey = best;
  return point;
}

int sample_band(const cv::Mat& grey, const TracePlan& plan, int scan, int centre,
                std::vector<double>& band_grey) {
  const int band_low = std::max(0, centre - plan.band_half_width);
  const int band_high = std::min(plan.cross_size - 1, centre + plan.band_half_width);
  // Reserved for the widest band: no allocation, and no capacity test per
  // sample.
  band_grey.resize(static_cast<std::size_t>(band_high - band_low + 1));
  double* const values = band_grey.data();
  for (int c = band_low; c <= band_high; ++c) {
    values[c - band_low] = grey.at<std::uint8_t>(to_image(plan.by_rows, scan, c));
  }
  return band_low;
}

double local_ground(const std::vector<double>& band_grey, std::vector<double>& sorted) {
  sorted.assign(band_grey.begin(), band_grey.end());
  auto middle = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), middle, sorted.end());
  return *middle;
}

double water_width(const cv::Mat& frame, const TracePlan& plan, int scan, int band_low,
                   const std::vector<double>& band_grey, double ground,
                   const LandingDetectorParams& params) {
  double width = 0.0;
  const int band_high = band_low + static_cast<int>(band_grey.size()) - 1;
  for (int c = band_low; c <= band_high; ++c) {
    if (band_grey[static_cast<std::size_t>(c - band_low)] < ground + params.water_contrast_grey)
      continue;
    if (frame.channels() == 3) {
      const cv::Vec3b& pixel = frame.at<cv::Vec3b>(to_image(plan.by_rows, scan, c));
      if (pixel[2] - pixel[0] > params.max_red_over_blue) continue;  // fire-coloured, not water
    }
    width += 1.0;
  }
  return width;
}

CoherentEndTest::CoherentEndTest(const LandingDetectorParams& params)
    : threshold_(params.end_threshold),
      step_(params.end_test_step),
      confirm_steps_(params.end_confirm_steps) {}

bool CoherentEndTest::ends_at(const std::vector<PatchColour>& colours, int step_index) {
  if (step_index < step_) return false;
  const auto i = static_cast<std::size_t>(step_index - step_);
  const auto j = static_cast<std::size_t>(step_index);
  above_ = termination_t1(colours[j], colours[i]) >= threshold_ ? above_ + 1 : 0;
  return above_ >= confirm_steps_;
}

std::size_t CoherentEndTest::last_coherent_step(int step_index) const {
  const auto i = static_cast<std::size_t>(step_index - step_);
  return i + 1 - static_cast<std::size_t>(confirm_steps_) + static_cast<std::size_t>(step_ / 2);
}

double fire_coloured_share(const std::vector<PatchColour>& colours, std::size_t count,
                           double max_red_over_blue) {
  count = std::min(count, colours.size());
  if (count == 0) return 0.0;
  std::size_t fire_coloured = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (colours[i].red - colours[i].blue > max_red_over_blue) ++fire_coloured;
  }
  return static_cast<double>(fire_coloured) / static_cast<double>(count);
}

std::size_t trace_coherent_jet(const cv::Mat& frame, const cv::Mat& grey, const TracePlan& plan,
                               const LandingDetectorParams& params, TraceBuffers& buffers,
                               std::vector<cv::Point2d>& points) {
  buffers.colours.clear();
  buffers.water_width_px.clear();
  buffers.peak_grey.clear();
  buffers.ground_grey.clear();
  CoherentEndTest end_test(params);
  int scan = plan.start_scan;
  double cross = plan.start_cross;
  int last_water_step = 0;
  double ground = 0.0;
  bool end_found = false;
  std::size_t coherent_end = 0;
  for (int step_index = 0; scan >= 0 && scan < plan.scan_size; scan += plan.step, ++step_index) {
    const TracePoint point = maximum_grey_point(grey, plan, scan, cross, buffers.window_grey);
    cross = point.cross;
    points.emplace_back(plan.by_rows ? cv::Point2d(cross, scan) : cv::Point2d(scan, cross));
    const int centre = static_cast<int>(std::lround(cross));
    buffers.colours.push_back(patch_colour(frame, plan.by_rows, scan, centre, plan.along));

    // Across the trace: the local ground and how wide the water is here,
    // for the jet's own width. The ground changes slowly along the jet:
    // its median every 4 steps.
    const int band_low = sample_band(grey, plan, scan, centre, buffers.band_grey);
    if (step_index % 4 == 0) ground = local_ground(buffers.band_grey, buffers.sorted);
    buffers.water_width_px.push_back(
        water_width(frame, plan, scan, band_low, buffers.band_grey, ground, params));
    buffers.ground_grey.push_back(ground);
    buffers.peak_grey.push_back(point.peak_grey);
    if (buffers.colours.back().grey >= ground + params.water_contrast_grey) {
      last_water_step = step_index;
    }
    // The trace stops at the coherent jet's end: the walk along the path
    // goes on beyond. Only a step with water is tested.
    if (step_index == last_water_step && end_test.ends_at(buffers.colours, step_index)) {
      end_found = true;
      coherent_end = end_test.last_coherent_step(step_index);
      break;
    }
    if (step_index - last_water_step > plan.max_gap_steps) break;
  }
  const auto water_end = static_cast<std::size_t>(last_water_step);
  if (!end_found) coherent_end = water_end;
  return std::min(coherent_end, water_end);
}

}  // namespace firetrack::vision::detail
