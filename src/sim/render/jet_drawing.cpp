// The jet drawn from its projected 3-D centreline with the generator's
// rasteriser: a stream polygon whose width follows the water's depth, then
// ligaments and droplets, then the splash from the water's footprint on the
// ground (wet ground, droplets thrown forward, foam, mist drifting downwind).

#include "jet_drawing.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <optional>

#include "firetrack/synthetic/drawing.hpp"
#include "ground_rendering.hpp"
#include "scene_objects.hpp"

namespace firetrack::sim::render {
namespace {

namespace syn = synthetic::drawing;

constexpr double kNearM = 0.05;           // the jet is clipped this close to the lens
constexpr double kSampleSpacingPx = 3.0;  // along the projected centreline
constexpr int kMaxSamplesPerSegment = 400;
// The water's width grows slowly along the jet (it spreads and entrains air).
constexpr double kSpreadPerM = 0.0015;
constexpr double kMinWidthPx = 1.5;
// Water is colour-consistent along the stream: bluish white at this grey
// under the sky's diffuse light.
constexpr float kBrightness = 215.0F;
const cv::Vec3f kWaterColour(std::min(255.0F, 1.06F * kBrightness), kBrightness,
                             0.94F * kBrightness);
// Sunlight on water (back-lit and front-lit). Thin spray and mist scatter
// once, and drops much larger than the wavelength scatter mostly forward:
// the Henyey-Greenstein phase function with the asymmetry of water clouds,
// about 0.85 (J. E. Hansen, L. D. Travis, "Light scattering in planetary
// atmospheres", Space Science Reviews 16, 527-610, 1974), so that spray
// between the camera and the sun glows and spray lit from behind the camera
// fades. The stream and the dense spray are optically thick and scatter many
// times, like a cloud: bright on their sunlit side, dimmer on the side away
// from the sun. The thick stream's two figures are chosen, not measured.
constexpr double kAsymmetry = 0.85;
constexpr double kThickLitSide = 1.1;  // of its brightness under the diffuse sky
constexpr double kThickFarSide = 0.45;
// Thin spray: past this it is white however strongly lit; below this the
// sky's light it scatters several times still shows.
constexpr double kMaxThinGain = 1.18;
constexpr double kMinThinGain = 0.3;

double henyey_greenstein(double cos_angle) {
  const double g2 = kAsymmetry * kAsymmetry;
  return (1.0 - g2) / std::pow(1.0 + g2 - 2.0 * kAsymmetry * cos_angle, 1.5);
}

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

// The splash, drawn from the footprint the droplets make on the ground (the
// world's standard deviations along and across the range about its
// centroid, the truth), never as a disc: the ground darkens where the water
// fell, droplets and the spray they throw up lie over the footprint (the
// spray thrown forward along the water's travel), foam where most water
// comes down, and mist that the wind carries downwind.
//
// The constants are the water's:
// - wet ground reflects less (kWetGroundBrightness, ground_rendering.hpp);
//   where the world keeps a wet map (RenderedJet::wet_ground) the ground is
//   darkened from it instead, and stays so after the water has gone;
// - the mist is the spray's fine drops, about 0.2 mm, whose terminal speed
//   is about 0.7 m/s (Gunn and Kinzer, J. Meteorology 6, 243-248, 1949);
//   thrown up about 0.5 m they drift downwind by wind * 0.5 / 0.7 before
//   settling;
// - a drop that lands obliquely throws its secondary drops forward, along
//   its horizontal motion, at a fraction of its impact speed (A. L. Yarin,
//   "Drop impact dynamics", Annu. Rev. Fluid Mech. 38, 159-192, 2006): at
//   15 to 20 m/s of impact, a few m/s, which carries them about a metre.
constexpr double kMistRiseM = 0.5;
constexpr double kMistFallMps = 0.7;
// The footprint is never smaller than the drops' own bounce about it.
constexpr double kMinFootprintM = 0.15;
constexpr double kSprayThrowM = 1.0;

// Pixels per metre of ground about a point: the columns are the image's
// motion per metre along ground x and y.
std::optional<Eigen::Matrix2d> ground_jacobian(const CameraView& view, const Eigen::Vector2d& at_m,
                                               double step_m) {
  const Eigen::Vector3d c(at_m.x(), at_m.y(), 0.0);
  const auto east = view.project(c + Eigen::Vector3d(step_m, 0.0, 0.0));
  const auto west = view.project(c - Eigen::Vector3d(step_m, 0.0, 0.0));
  const auto north = view.project(c + Eigen::Vector3d(0.0, step_m, 0.0));
  const auto south = view.project(c - Eigen::Vector3d(0.0, step_m, 0.0));
  if (!east || !west || !north || !south) return std::nullopt;
  const cv::Point2d dx = (east->pixel_px - west->pixel_px) * (0.5 / step_m);
  const cv::Point2d dy = (north->pixel_px - south->pixel_px) * (0.5 / step_m);
  Eigen::Matrix2d jacobian;
  jacobian << dx.x, dy.x, dx.y, dy.y;
  return jacobian;
}

// The image ellipse of a ground ellipse with half axes (along, across)
// metres on the unit vectors (along_unit, its normal).
struct ImageEllipse {
  cv::Size2d half_axes;
  double angle_deg = 0.0;
};
ImageEllipse image_ellipse(const Eigen::Matrix2d& jacobian, const Eigen::Vector2d& along_unit,
                           double along_m, double across_m) {
  Eigen::Matrix2d axes;
  axes.col(0) = along_unit * along_m;
  axes.col(1) = Eigen::Vector2d(-along_unit.y(), along_unit.x()) * across_m;
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(jacobian * axes, Eigen::ComputeFullU);
  return {{std::max(svd.singularValues()(0), 0.5), std::max(svd.singularValues()(1), 0.5)},
          std::atan2(svd.matrixU()(1, 0), svd.matrixU()(0, 0)) * 180.0 / CV_PI};
}

void draw_splash(cv::Mat& frame, const CameraView& view, const RenderedJet& jet,
                 const WaterLight& light, cv::RNG& rng) {
  if (!(jet.splash_radius_m > 0.0)) return;
  const Eigen::Vector2d centre_m = jet.landing_m;
  const Eigen::Vector2d along = jet.footprint_along_unit.norm() > 1e-9
                                    ? Eigen::Vector2d(jet.footprint_along_unit.normalized())
                                    : Eigen::Vector2d::UnitX();
  const Eigen::Vector2d across(-along.y(), along.x());
  const double along_m = std::max(jet.footprint_along_m, kMinFootprintM);
  const double across_m = std::max(jet.footprint_across_m, kMinFootprintM);
  const auto centre = view.project({centre_m.x(), centre_m.y(), 0.0});
  const auto jacobian = ground_jacobian(view, centre_m, 0.25 * across_m);
  if (!centre || !jacobian) return;
  const Eigen::Vector2d drift_m = jet.wind_mps * (kMistRiseM / kMistFallMps);
  const cv::Point2d c = centre->pixel_px;
  auto pixel_at = [&](const Eigen::Vector2d& offset_m) {
    const Eigen::Vector2d px = *jacobian * offset_m;
    return c + cv::Point2d(px.x(), px.y());
  };
  // The pixels it may touch: three deviations of the footprint, the mist's
  // drift and spread.
  const double reach_m = 3.0 * std::max({along_m, across_m, kSprayThrowM}) + drift_m.norm();
  const double reach_px = jacobian->norm() * reach_m + 4.0;
  if (!(reach_px < 2.0 * std::max(frame.cols, frame.rows))) return;
  const cv::Rect roi = syn::clip_roi(
      frame.size(), cv::Rect2d(c.x - reach_px, c.y - reach_px, 2.0 * reach_px, 2.0 * reach_px));
  if (roi.empty()) return;
  const ImageEllipse footprint = image_ellipse(*jacobian, along, along_m, across_m);
  const double minor_px = footprint.half_axes.height;

  // Wet ground: dark over about two deviations, patchy (unless the world's
  // wet map has darkened it already).
  if (jet.wet_ground.wetness.empty()) {
    syn::Canvas wet(roi);
    wet.ellipse(c, footprint.half_axes * 2.2, footprint.angle_deg);
    cv::Mat wetness = wet.field(0.6 * minor_px + 0.5);
    const cv::Mat patches = syn::smooth_noise(roi.size(), std::max(2.0, minor_px / 2.0), rng);
    wetness = wetness.mul(0.8 + 0.2 * patches);
    syn::blend_colour(frame, roi, wetness, {0.0F, 0.0F, 0.0F},
                      static_cast<float>(1.0 - kWetGroundBrightness));
  }

  // Mist: from the footprint downwind, widening and thinning as it goes.
  syn::Canvas mist(roi);
  constexpr int kPuffs = 6;
  for (int k = 0; k < kPuffs; ++k) {
    const double share = static_cast<double>(k) / (kPuffs - 1);
    const double grow = 1.0 + 0.25 * share * drift_m.norm() / std::max(along_m, across_m);
    const double level = 255.0 * (1.0 - 0.75 * share);
    mist.ellipse(pixel_at(share * drift_m), footprint.half_axes * (1.6 * grow), footprint.angle_deg,
                 cv::Scalar(level));
  }
  cv::Mat veil = mist.field(0.5 * minor_px + 0.5);
  veil = veil.mul(0.6 + 0.4 * syn::smooth_noise(roi.size(), std::max(2.0, minor_px / 2.5), rng));
  syn::blend_colour(frame, roi, veil, cv::Vec3f(205.0F, 206.0F, 204.0F) * light.thin_spray, 0.4F);

  // Foam and the dense spray cloud where most of the water comes down:
  // over the footprint's core, and never narrower than half the throw (the
  // cloud the impact raises).
  syn::Canvas foam(roi);
  const ImageEllipse core =
      image_ellipse(*jacobian, along, std::max(0.8 * along_m, 0.5 * kSprayThrowM),
                    std::max(0.8 * across_m, 0.5 * kSprayThrowM));
  foam.ellipse(pixel_at(0.25 * kSprayThrowM * along), core.half_axes, core.angle_deg);
  syn::blend_colour(frame, roi, foam.field(0.4 * minor_px + 0.5),
                    cv::Vec3f(222.0F, 224.0F, 224.0F) * light.thick, 0.45F);

  // Droplets over the footprint, and the spray they throw forward (dense:
  // lit as the stream is).
  syn::Canvas spray(roi);
  const double area_px = footprint.half_axes.width * footprint.half_axes.height;
  const double throw_px = kSprayThrowM * jacobian->norm() / std::sqrt(2.0);
  const int count = std::clamp(static_cast<int>(1.5 * area_px + 2.0 * throw_px), 60, 1500);
  const double drop_px = std::clamp(0.03 * jacobian->norm() / std::sqrt(2.0), 0.6, 2.0);
  for (int i = 0; i < count; ++i) {
    const bool thrown = i % 5 < 2;
    // Thrown drops: forward by up to the throw, spread as far across.
    const double throw_m = std::max(kSprayThrowM, along_m);
    const double p = thrown ? throw_m * (0.5 + 0.4 * rng.gaussian(1.0)) : rng.gaussian(along_m);
    const double q =
        thrown ? rng.gaussian(0.5 * std::max(kSprayThrowM, across_m)) : rng.gaussian(across_m);
    const double level = 255.0 * rng.uniform(0.3, 0.8);  // one draw per statement
    spray.circle(pixel_at(p * along + q * across), drop_px * rng.uniform(0.5, 1.3),
                 cv::Scalar(level));
  }
  syn::blend_colour(frame, roi, spray.field(0.0), cv::Vec3f(228.0F, 229.0F, 228.0F) * light.thick,
                    1.0F);
}

// The splash without RenderSettings::footprint_splash: the ground circle of
// splash_radius_m round the landing point, drawn through the local
// projection of the ground there.
void draw_circle_splash(cv::Mat& frame, const CameraView& view, const RenderedJet& jet,
                        cv::RNG& rng) {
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
    const double a = rng.uniform(0.0, (2.0 * CV_PI));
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

WaterLight water_light(const CameraView& view, const Sunlight& sun) {
  // The diffuse sky lights the water from all round; the sun's share by the
  // scattering angle between its light and the view (0: the sun straight
  // ahead of the camera), its irradiance on the thin spray against the
  // ground's by 1 / sin(elevation).
  const double d = std::clamp(sun.direct_share, 0.0, 1.0);
  if (d == 0.0) return {};
  const double azimuth = sun.azimuth_deg * CV_PI / 180.0;
  const double elevation = std::clamp(sun.elevation_deg, 1.0, 90.0) * CV_PI / 180.0;
  const Eigen::Vector3d toward_sun(std::cos(elevation) * std::cos(azimuth),
                                   std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  const double cos_angle = toward_sun.dot(view.world_from_camera_rotation().col(2));
  const double lit_side = 0.5 * (1.0 - cos_angle);
  const double thick = kThickFarSide + (kThickLitSide - kThickFarSide) * lit_side;
  const double thin = std::clamp(henyey_greenstein(cos_angle) / std::max(std::sin(elevation), 0.3),
                                 kMinThinGain, kMaxThinGain);
  return {static_cast<float>((1.0 - d) + d * thick), static_cast<float>((1.0 - d) + d * thin)};
}

void draw_water_jet(cv::Mat& frame, const CameraView& view, const RenderedJet& jet,
                    const Sunlight& sun, bool footprint_splash, std::uint64_t frame_index,
                    std::uint64_t seed, JetWorkspace& workspace) {
  if (!jet.present) {
    return;
  }
  sample_jet(view, jet, workspace);
  const WaterLight light = water_light(view, sun);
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
    const cv::Vec3f colour = kWaterColour * light.thick;
    syn::blend_colour(frame, roi, sheath.field(1.5), colour, 0.25F);
    syn::blend_colour(frame, roi, water.field(0.4), colour, 0.97F);
  }
  if (footprint_splash) {
    draw_splash(frame, view, jet, light, rng);
  } else {
    draw_circle_splash(frame, view, jet, rng);
  }
}

}  // namespace firetrack::sim::render
