// The jet drawn from its projected 3-D centreline with the generator's
// rasteriser: a stream polygon whose width follows the water's depth, then
// ligaments and droplets, then the splash as a projected ground circle.

#include "jet_drawing.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "firetrack/synthetic/drawing.hpp"
#include "scene_objects.hpp"

namespace firetrack::sim::render {
namespace {

namespace syn = synthetic::drawing;

constexpr double kTwoPi = 6.283185307179586;
constexpr double kNearM = 0.05;           // the jet is clipped this close to the lens
constexpr double kSampleSpacingPx = 3.0;  // along the projected centreline
constexpr int kMaxSamplesPerSegment = 400;
// The water's width grows slowly along the jet (it spreads and entrains air).
constexpr double kSpreadPerM = 0.0015;
constexpr double kMinWidthPx = 1.5;
// Water is colour-consistent along the stream: bluish white at this grey.
constexpr float kBrightness = 215.0F;
const cv::Vec3f kWaterColour(std::min(255.0F, 1.06F * kBrightness), kBrightness,
                             0.94F * kBrightness);

cv::Point2d unit_normal(cv::Point2d d) {
  const double n = std::hypot(d.x, d.y);
  return n > 1e-9 ? cv::Point2d(-d.y / n, d.x / n) : cv::Point2d(1.0, 0.0);
}

// A run of in-view samples, [first, last).
struct Run {
  std::size_t first = 0;
  std::size_t last = 0;
};

std::vector<Run> runs_of(const std::vector<JetSample>& samples, double from_m, double to_m) {
  std::vector<Run> runs;
  Run run;
  bool open = false;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const JetSample& s = samples[i];
    const bool take = s.in_view && s.length_m >= from_m && s.length_m <= to_m;
    if (take && !open) {
      run.first = i;
      open = true;
    } else if (!take && open) {
      run.last = i;
      runs.push_back(run);
      open = false;
    }
  }
  if (open) {
    run.last = samples.size();
    runs.push_back(run);
  }
  return runs;
}

// The stream's outline over a run at `scale` times its width.
std::vector<cv::Point2d> outline(const std::vector<JetSample>& s, const Run& run, double scale) {
  std::vector<cv::Point2d> left;
  std::vector<cv::Point2d> right;
  for (std::size_t i = run.first; i < run.last; ++i) {
    const std::size_t a = i > run.first ? i - 1 : i;
    const std::size_t b = i + 1 < run.last ? i + 1 : i;
    const cv::Point2d n =
        unit_normal(s[b].pixel_px - s[a].pixel_px) * (0.5 * scale * s[i].width_px);
    left.push_back(s[i].pixel_px + n);
    right.push_back(s[i].pixel_px - n);
  }
  left.insert(left.end(), right.rbegin(), right.rend());
  return left;
}

// A point along a run by image arc length.
struct RunWalker {
  const std::vector<JetSample>& s;
  Run run;
  std::vector<double> arc;  // cumulative, from run.first
  RunWalker(const std::vector<JetSample>& samples, const Run& r) : s(samples), run(r) {
    arc.push_back(0.0);
    for (std::size_t i = run.first + 1; i < run.last; ++i) {
      arc.push_back(arc.back() + cv::norm(s[i].pixel_px - s[i - 1].pixel_px));
    }
  }
  double length() const { return arc.back(); }
  struct At {
    cv::Point2d p, normal;
    double width_px, length_m;
  };
  At at(double l) const {
    const auto it = std::upper_bound(arc.begin(), arc.end(), l);
    const std::size_t k = std::clamp<std::size_t>(static_cast<std::size_t>(it - arc.begin()), 1,
                                                  std::max<std::size_t>(arc.size() - 1, 1));
    const std::size_t i0 = run.first + k - 1;
    const std::size_t i1 = std::min(run.first + k, run.last - 1);
    const double span = arc.size() > 1 ? arc[k] - arc[k - 1] : 0.0;
    const double w = span > 1e-9 ? std::clamp((l - arc[k - 1]) / span, 0.0, 1.0) : 0.0;
    const JetSample& a = s[i0];
    const JetSample& b = s[i1];
    return {a.pixel_px + (b.pixel_px - a.pixel_px) * w, unit_normal(b.pixel_px - a.pixel_px),
            a.width_px + (b.width_px - a.width_px) * w, a.length_m + (b.length_m - a.length_m) * w};
  }
};

// Beyond breakup: ligaments, then droplets scattering wider and thinning
// out, with the ground showing in the gaps (as the generator's jet).
void draw_broken(const std::vector<JetSample>& samples, const Run& run, double breakup_m,
                 double total_m, syn::Canvas& water, syn::Canvas& sheath, cv::RNG& rng) {
  if (run.last - run.first < 2) {
    return;
  }
  const RunWalker walk(samples, run);
  const double broken_m = std::max(total_m - breakup_m, 1e-6);
  double l = 0.0;
  while (l < walk.length()) {
    const RunWalker::At here = walk.at(l);
    const double frac = std::clamp((here.length_m - breakup_m) / broken_m, 0.0, 1.0);
    const double w = here.width_px;
    if (frac < 0.3) {
      const double piece = w * rng.uniform(1.5, 3.5);
      const RunWalker::At end = walk.at(l + piece);
      const double off = rng.gaussian(0.15 * w);
      water.line(here.p + here.normal * off, end.p + here.normal * off, 0.85 * w,
                 cv::Scalar(255.0 * rng.uniform(0.85, 1.0)));
      l += piece + w * rng.uniform(0.4, 1.2) * (1.0 + frac);
    } else {
      const int drops = 1 + static_cast<int>(rng.uniform(0, 2));
      for (int k = 0; k < drops; ++k) {
        const cv::Point2d p = here.p + here.normal * rng.gaussian(w * (0.3 + 2.0 * frac));
        // One draw per statement: the order of a call's arguments is
        // unspecified, and a seed must give the same frame with every compiler.
        const double level = 255.0 * rng.uniform(0.8, 1.0);
        water.circle(p, std::max(0.9, 0.5 * w * rng.uniform(0.6, 1.1)), cv::Scalar(level));
      }
      sheath.circle(here.p, w * (0.9 + 1.2 * frac), cv::Scalar(200.0));
      l += w * rng.uniform(0.6, 1.6) * (1.0 + 0.5 * frac);
    }
  }
}

// The splash: the ground circle of splash_radius_m round the landing point,
// drawn through the local projection of the ground there (an ellipse).
void draw_splash(cv::Mat& frame, const CameraView& view, const RenderedJet& jet, cv::RNG& rng) {
  const double radius_m = std::max(jet.splash_radius_m, 0.05);
  const Eigen::Vector3d centre_m(jet.landing_m.x(), jet.landing_m.y(), 0.0);
  const auto centre = view.project(centre_m);
  const auto east = view.project(centre_m + Eigen::Vector3d(0.5 * radius_m, 0.0, 0.0));
  const auto west = view.project(centre_m - Eigen::Vector3d(0.5 * radius_m, 0.0, 0.0));
  const auto north = view.project(centre_m + Eigen::Vector3d(0.0, 0.5 * radius_m, 0.0));
  const auto south = view.project(centre_m - Eigen::Vector3d(0.0, 0.5 * radius_m, 0.0));
  if (!centre || !east || !west || !north || !south) {
    return;
  }
  // Pixels per metre of ground about the landing point, and the ellipse a
  // ground circle of unit radius becomes.
  Eigen::Matrix2d jacobian;
  const cv::Point2d dx = (east->pixel_px - west->pixel_px) * (1.0 / radius_m);
  const cv::Point2d dy = (north->pixel_px - south->pixel_px) * (1.0 / radius_m);
  jacobian << dx.x, dy.x, dx.y, dy.y;
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(jacobian, Eigen::ComputeFullU);
  const double major = radius_m * svd.singularValues()(0);
  const double minor = std::max(radius_m * svd.singularValues()(1), 1.0);
  const double angle_deg = std::atan2(svd.matrixU()(1, 0), svd.matrixU()(0, 0)) * 180.0 / CV_PI;
  if (!(major > 0.5) || major > 2.0 * std::max(frame.cols, frame.rows)) {
    return;
  }
  const cv::Point2d c = centre->pixel_px;
  const double reach = 1.6 * major + 2.0;
  const cv::Rect roi =
      syn::clip_roi(frame.size(), cv::Rect2d(c.x - reach, c.y - reach, 2.0 * reach, 2.0 * reach));
  if (roi.empty()) {
    return;
  }
  // Mist: a patchy, translucent white-grey veil over the ground.
  syn::Canvas mist(roi);
  const double mist_angle_deg = angle_deg + rng.uniform(-8.0, 8.0);  // one draw per statement
  mist.ellipse(c, {0.9 * major * rng.uniform(0.95, 1.05), 0.9 * minor * rng.uniform(0.95, 1.05)},
               mist_angle_deg);
  cv::Mat veil = mist.field(0.3 * minor);
  const cv::Mat patches = syn::smooth_noise(roi.size(), std::max(2.0, minor / 3.0), rng);
  veil = veil.mul(0.65 + 0.35 * patches);
  syn::blend_colour(frame, roi, veil, {200.0F, 202.0F, 202.0F}, 0.7F);
  // Foam where the stream hits the ground.
  syn::Canvas foam(roi);
  foam.ellipse(c, {0.3 * major, 0.3 * minor}, angle_deg);
  syn::blend_colour(frame, roi, foam.field(0.12 * minor + 0.5), {222.0F, 224.0F, 224.0F}, 0.4F);
  // Spray: droplets thrown all round on the ground, denser near the centre.
  syn::Canvas spray(roi);
  const double mean_px = 0.5 * (major + minor);
  const int count = std::min(900, static_cast<int>(5.0 * mean_px) + 8);
  const double drop = std::clamp(mean_px / 30.0, 0.6, 1.6);
  for (int i = 0; i < count; ++i) {
    const double a = rng.uniform(0.0, kTwoPi);
    const double d = radius_m * std::pow(rng.uniform(0.0, 1.0), 0.7);
    const Eigen::Vector2d offset = jacobian * Eigen::Vector2d(d * std::cos(a), d * std::sin(a));
    const double level = 255.0 * rng.uniform(0.25, 0.6);  // one draw per statement
    spray.circle(c + cv::Point2d(offset.x(), offset.y()), drop * rng.uniform(0.5, 1.3),
                 cv::Scalar(level));
  }
  syn::blend_colour(frame, roi, spray.field(0.0), {226.0F, 228.0F, 228.0F}, 1.0F);
}

}  // namespace

void sample_jet(const CameraView& view, const RenderedJet& jet, JetWorkspace& workspace) {
  std::vector<JetSample>& out = workspace.samples;
  out.clear();
  // The in-view samples' rays, projected together at the end.
  std::vector<cv::Point3d>& rays = workspace.rays;
  std::vector<cv::Point2d>& pixels = workspace.pixels;
  rays.clear();
  const auto& path = jet.trajectory_m;
  if (!jet.present || path.size() < 2) {
    return;
  }
  const double f = view.focal_px();
  const double outlet_m = std::max(jet.outlet_diameter_m, 0.0);
  auto push_break = [&out] {
    if (!out.empty() && out.back().in_view) {
      out.push_back(JetSample{});
    }
  };
  double along_m = 0.0;
  bool continuing = false;  // the last sample is this segment's start
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double segment_m = (path[i + 1] - path[i]).norm();
    const Eigen::Vector3d a = view.camera_from_world(path[i]);
    const Eigen::Vector3d b = view.camera_from_world(path[i + 1]);
    if (a.z() < kNearM && b.z() < kNearM) {
      push_break();
      continuing = false;
      along_m += segment_m;
      continue;
    }
    double t0 = 0.0;
    double t1 = 1.0;
    if (a.z() < kNearM) {
      t0 = (kNearM - a.z()) / (b.z() - a.z());
    } else if (b.z() < kNearM) {
      t1 = (kNearM - a.z()) / (b.z() - a.z());
    }
    const Eigen::Vector3d pa = a + t0 * (b - a);
    const Eigen::Vector3d pb = a + t1 * (b - a);
    const double length_px =
        std::min(1e5, f * (pa.head<2>() / pa.z() - pb.head<2>() / pb.z()).norm());
    const int n = std::clamp(static_cast<int>(std::ceil(length_px / kSampleSpacingPx)), 1,
                             kMaxSamplesPerSegment);
    for (int j = (continuing && t0 == 0.0) ? 1 : 0; j <= n; ++j) {
      const double t = t0 + (t1 - t0) * j / n;
      const Eigen::Vector3d p = a + t * (b - a);
      const Eigen::Vector2d normalised(p.x() / p.z(), p.y() / p.z());
      if (!view.in_field(normalised)) {
        push_break();
        continue;
      }
      const double s_m = along_m + t * segment_m;
      rays.emplace_back(normalised.x(), normalised.y(), 1.0);
      out.push_back({cv::Point2d(),
                     std::max(kMinWidthPx, (outlet_m + kSpreadPerM * s_m) * f / p.z()), s_m, true});
    }
    continuing = t1 == 1.0 && !out.empty() && out.back().in_view;
    if (t1 < 1.0) {
      push_break();
    }
    along_m += segment_m;
  }
  // The samples' pixels, all through the lens at once.
  view.pixels_from_normalised(rays, pixels);
  std::size_t next = 0;
  for (JetSample& sample : out) {
    if (sample.in_view) sample.pixel_px = pixels[next++];
  }
}

void draw_water_jet(cv::Mat& frame, const CameraView& view, const RenderedJet& jet,
                    std::uint64_t frame_index, std::uint64_t seed, JetWorkspace& workspace) {
  if (!jet.present) {
    return;
  }
  sample_jet(view, jet, workspace);
  const std::vector<JetSample>& samples = workspace.samples;
  cv::RNG rng = syn::make_rng(seed, syn::Stream::jet_frame, frame_index);
  double total_m = 0.0;
  for (std::size_t i = 0; i + 1 < jet.trajectory_m.size(); ++i) {
    total_m += (jet.trajectory_m[i + 1] - jet.trajectory_m[i]).norm();
  }
  const double breakup_m = std::clamp(jet.breakup_fraction, 0.0, 1.0) * total_m;

  // The pixels the jet may touch: the stream's half-width (its sheath is
  // 1.9 times as wide) and, beyond breakup, the droplets' scatter (three
  // standard deviations, 2.3 widths at the end) plus the blur.
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9, margin = 0.0;
  for (const JetSample& s : samples) {
    if (!s.in_view) {
      continue;
    }
    x0 = std::min(x0, s.pixel_px.x);
    x1 = std::max(x1, s.pixel_px.x);
    y0 = std::min(y0, s.pixel_px.y);
    y1 = std::max(y1, s.pixel_px.y);
    margin = std::max(margin, (s.length_m <= breakup_m ? 1.0 : 7.0) * s.width_px);
  }
  margin += 6.0;
  const cv::Rect roi =
      x1 >= x0
          ? syn::clip_roi(frame.size(), cv::Rect2d(x0 - margin, y0 - margin, x1 - x0 + 2.0 * margin,
                                                   y1 - y0 + 2.0 * margin))
          : cv::Rect();
  if (!roi.empty()) {
    // Stream, ligaments and droplets share one coverage canvas (one colour,
    // one opacity); the spray sheath round them is fainter and softer.
    syn::Canvas sheath(roi);
    syn::Canvas water(roi);
    for (const Run& run : runs_of(samples, 0.0, breakup_m)) {
      sheath.polygon(outline(samples, run, 1.9));
      water.polygon(outline(samples, run, 1.0));
      const JetSample& end = samples[run.last - 1];
      water.circle(end.pixel_px, 0.45 * end.width_px);
    }
    for (const Run& run : runs_of(samples, breakup_m, total_m + 1.0)) {
      draw_broken(samples, run, breakup_m, total_m, water, sheath, rng);
    }
    syn::blend_colour(frame, roi, sheath.field(1.5), kWaterColour, 0.25F);
    syn::blend_colour(frame, roi, water.field(0.4), kWaterColour, 0.97F);
  }
  draw_splash(frame, view, jet, rng);
}

}  // namespace firetrack::sim::render
