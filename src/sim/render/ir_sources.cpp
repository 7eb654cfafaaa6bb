// Fires, embers and flickering hot distractors in IR-filter frames, in 3-D
// through the true camera (ir_sources.hpp).

#include "ir_sources.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "firetrack/synthetic/drawing.hpp"
#include "firetrack/synthetic/flame_physics.hpp"

namespace firetrack::sim::render {
namespace {

namespace syn = synthetic::drawing;

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Nearer than this a source would fill the view: not drawn.
constexpr double kMinDepthM = 0.5;
// The optics' spread: a point's image is a Gaussian of this sigma (about
// 1.6 px across at half height, a good small lens on a 720p sensor).
constexpr double kPsfSigmaPx = 0.7;
// A knocked-down flame is thinner, so less of the band's radiance: its
// radiance falls to this share at the smallest intensity.
constexpr double kThinFlameShare = 0.55;
// The base layer's height as a share of the fire's diameter.
constexpr double kBaseLayerShare = 0.15;

// Embers: about this many glowing lumps per square metre of burnt area (at
// most kMaxEmbers), each 3 to 8 cm across, on a bed glowing at a third of
// them; their glow breathes slowly with the air (a few per cent at 0.2 to
// 0.5 Hz), nothing like a flame's pulsing.
constexpr double kEmbersPerM2 = 40.0;
constexpr int kMaxEmbers = 300;
constexpr double kEmberBedShare = 0.3;
constexpr double kEmberBreathing = 0.04;

// An exhaust: a pipe of 8 cm, its walls 60 K below the gas and of
// emissivity 0.8; the plume spreads as a turbulent jet (half-angle about
// 12 degrees), its gas cools by mixing (the excess temperature halving in
// about 5 pipe diameters), and it is optically thin: its band emissivity
// 1 - exp(-3 per metre * its width) (hot CO2 and water at exhaust
// concentrations; a flame's width of the same gas is thick).
constexpr double kPipeDiameterM = 0.08;
constexpr double kPipeWallColderK = 60.0;
constexpr double kPipeEmissivity = 0.8;
constexpr double kPlumeSpread = 0.21;  // tan(12 degrees)
constexpr double kPlumeAbsorptionPerM = 3.0;
constexpr double kAmbientK = 293.0;
constexpr int kPlumePuffs = 10;

// Water glints: a ripple facet is about 2 cm; this many facets per square
// metre of the surface may turn to the sun, each glinting in about a
// quarter of the ripples' cycles.
constexpr double kFacetM = 0.02;
constexpr double kFacetsPerM2 = 60.0;
constexpr int kMaxFacets = 400;
constexpr double kGlintShare = 0.25;

double range_to(const CameraView& view, const Eigen::Vector3d& point_m) {
  return (point_m - view.centre_m()).norm();
}

// The disc a ball of radius_m at point_m makes in the image.
std::optional<syn::ImageDisc> project_ball(const CameraView& view, const Eigen::Vector3d& point_m,
                                           double radius_m, double level) {
  const std::optional<ImagePoint> p = view.project(point_m);
  if (!p || p->depth_m < kMinDepthM) return std::nullopt;
  return syn::ImageDisc{p->pixel_px, radius_m * view.focal_px() / p->depth_m, level};
}

bool too_large(const CameraView& view, const syn::IrBodyField& field) {
  return field.roi.area() > view.size().area();
}

void add_field(cv::Mat& frame, const syn::IrBodyField& field, double amplitude) {
  if (field.roi.empty()) return;
  syn::add_grey(frame, field.roi, field.intensity, static_cast<float>(amplitude));
}

void draw_flame(cv::Mat& frame, const CameraView& view, const RenderedFire& fire, double time_s,
                std::uint64_t seed, double background_level) {
  synthetic::FireBody body;
  body.centre_m = fire.ground_m;
  body.diameter_m = fire.diameter_m;
  body.flame_height_m = fire.flame_height_m;
  body.intensity = fire.intensity;
  body.wind_mps = fire.wind_mps;
  const synthetic::FlameShape3d shape = synthetic::flame_shape_3d(body, time_s, seed, fire.index);
  // The flame's base layer: flames rise from the whole burning surface, so
  // its lowest part is a short wall of flame over the bed's edge (the
  // bed's ring and the same ring kBaseLayerShare of the diameter up, their
  // outline), whose near rim is the flame's lowest point seen from above.
  std::vector<cv::Point2f> outline;
  outline.reserve(2 * shape.bed_ring_m.size());
  const double layer_m =
      std::min(kBaseLayerShare * fire.diameter_m, 0.5 * std::max(shape.height_m, 0.0));
  bool bed_in_view = true;
  for (const Eigen::Vector3d& point : shape.bed_ring_m) {
    for (const double z : {0.0, layer_m}) {
      const std::optional<ImagePoint> p = view.project(point + Eigen::Vector3d(0.0, 0.0, z));
      if (!p || p->depth_m < kMinDepthM) {
        bed_in_view = false;
        break;
      }
      outline.emplace_back(static_cast<float>(p->pixel_px.x), static_cast<float>(p->pixel_px.y));
    }
    if (!bed_in_view) break;
  }
  std::vector<cv::Point2d> bed;
  if (bed_in_view && outline.size() >= 3) {
    std::vector<cv::Point2f> hull;
    cv::convexHull(outline, hull);
    for (const cv::Point2f& p : hull) bed.emplace_back(p.x, p.y);
  }
  std::vector<syn::ImageDisc> discs;
  discs.reserve(shape.puffs.size());
  for (const synthetic::FlamePuff& puff : shape.puffs) {
    if (const auto disc = project_ball(view, puff.centre_m, puff.radius_m, puff.radiance)) {
      discs.push_back(*disc);
    }
  }
  if (discs.empty()) return;
  const syn::IrBodyField field =
      syn::rasterise_ir_body(frame.size(), bed, synthetic::kBedRadiance, discs, kPsfSigmaPx);
  if (too_large(view, field)) return;
  const double intensity = std::clamp(fire.intensity, 0.0, 1.0);
  const double radiance = kThinFlameShare + (1.0 - kThinFlameShare) * intensity;
  const Eigen::Vector3d centre(fire.ground_m.x(), fire.ground_m.y(), 0.5 * shape.height_m);
  const double transmittance = synthetic::band_transmittance(range_to(view, centre));
  add_field(frame, field, (kFlameCoreGrey - background_level) * radiance * transmittance);
}

void draw_embers(cv::Mat& frame, const CameraView& view, const RenderedFire& fire, double time_s,
                 std::uint64_t seed, double background_level) {
  const double radius_m = 0.5 * std::max(fire.burnt_diameter_m, 0.05);
  const double area_m2 = std::numbers::pi * radius_m * radius_m;
  const int count = std::clamp(static_cast<int>(kEmbersPerM2 * area_m2), 3, kMaxEmbers);
  cv::RNG own = syn::make_rng(seed, syn::Stream::flame_static, fire.index, 0xE3BE);
  std::vector<syn::ImageDisc> discs;
  discs.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double r = radius_m * std::sqrt(own.uniform(0.0, 1.0));
    const double angle = own.uniform(0.0, kTwoPi);
    const double size_m = own.uniform(0.015, 0.04);
    const double level = own.uniform(0.5, 1.0);
    const double breath_hz = own.uniform(0.2, 0.5);
    const double phase = own.uniform(0.0, kTwoPi);
    const Eigen::Vector3d at(fire.ground_m.x() + r * std::cos(angle),
                             fire.ground_m.y() + r * std::sin(angle), 0.0);
    const double breathing = 1.0 + kEmberBreathing * std::sin(kTwoPi * breath_hz * time_s + phase);
    if (const auto disc = project_ball(view, at, size_m, level * breathing)) discs.push_back(*disc);
  }
  std::vector<cv::Point2d> bed;
  constexpr int kRing = 20;
  for (int k = 0; k < kRing; ++k) {
    const double angle = kTwoPi * k / kRing;
    const auto p = view.project({fire.ground_m.x() + radius_m * std::cos(angle),
                                 fire.ground_m.y() + radius_m * std::sin(angle), 0.0});
    if (!p || p->depth_m < kMinDepthM) {
      bed.clear();
      break;
    }
    bed.push_back(p->pixel_px);
  }
  if (discs.empty()) return;
  const syn::IrBodyField field =
      syn::rasterise_ir_body(frame.size(), bed, kEmberBedShare, discs, kPsfSigmaPx);
  if (too_large(view, field)) return;
  const double transmittance =
      synthetic::band_transmittance(range_to(view, {fire.ground_m.x(), fire.ground_m.y(), 0.0}));
  add_field(frame, field, (kFlameCoreGrey - background_level) * fire.residue_glow * transmittance);
}

// A smooth random signal of time, about [-1, 1]: sines of incommensurate
// frequencies around `hz`.
double wobble(double time_s, double hz, double phase) {
  return (std::sin(kTwoPi * hz * time_s + phase) +
          0.7 * std::sin(kTwoPi * 1.618 * hz * time_s + 2.0 * phase) +
          0.5 * std::sin(kTwoPi * 2.718 * hz * time_s + 3.0 * phase)) /
         2.2;
}

void draw_exhaust(cv::Mat& frame, const CameraView& view, const ScenarioDistractor& exhaust,
                  std::size_t index, double time_s, std::uint64_t seed, double background_level) {
  const double gas_k = exhaust.temperature_c + 273.15;
  const double pipe_k = std::max(kAmbientK, gas_k - kPipeWallColderK);
  const double direction_rad = exhaust.direction_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d outlet(exhaust.x_m, exhaust.y_m, exhaust.height_m);
  const Eigen::Vector3d out(std::cos(direction_rad), std::sin(direction_rad), 0.0);
  cv::RNG own = syn::make_rng(seed, syn::Stream::distractor, index, 0xE7A);
  const double phase = own.uniform(0.0, kTwoPi);
  const auto frame_key = static_cast<std::uint64_t>(std::llround(time_s * 1000.0));
  cv::RNG now = syn::make_rng(seed, syn::Stream::distractor, index, frame_key ^ 0xE7A0);

  std::vector<syn::ImageDisc> discs;
  // The pipe's end, steady.
  if (const auto pipe = project_ball(view, outlet, 0.5 * kPipeDiameterM,
                                     kPipeEmissivity * synthetic::band_radiance_share(pipe_k))) {
    discs.push_back(*pipe);
  }
  // The plume: out of the pipe, rising as it cools, its eddies flickering
  // (turbulence, broadband: several per second and faster).
  const double length_m = std::max(exhaust.size_m, 0.1);
  for (int k = 0; k < kPlumePuffs; ++k) {
    const double s = length_m * (k + 0.5) / kPlumePuffs;
    const double width_m = kPipeDiameterM + 2.0 * kPlumeSpread * s;
    const double excess_k = (gas_k - kAmbientK) / (1.0 + s / (5.0 * kPipeDiameterM));
    const double emissivity = 1.0 - std::exp(-kPlumeAbsorptionPerM * width_m);
    const double eddy = 1.0 + 0.35 * wobble(time_s, 6.0, phase + k) + now.gaussian(0.15);
    const Eigen::Vector3d at =
        outlet + s * out + Eigen::Vector3d(0.0, 0.0, 0.3 * s * s) +
        Eigen::Vector3d(now.gaussian(0.15), now.gaussian(0.15), now.gaussian(0.15)) * width_m;
    const double level = std::clamp(
        emissivity * synthetic::band_radiance_share(kAmbientK + excess_k) * eddy, 0.0, 1.0);
    if (const auto disc = project_ball(view, at, 0.5 * width_m, level)) discs.push_back(*disc);
  }
  if (discs.empty()) return;
  const syn::IrBodyField field = syn::rasterise_ir_body(frame.size(), {}, 0.0, discs, kPsfSigmaPx);
  if (too_large(view, field)) return;
  const double transmittance = synthetic::band_transmittance(range_to(view, outlet));
  add_field(frame, field, (kFlameCoreGrey - background_level) * transmittance);
}

void draw_glints(cv::Mat& frame, const CameraView& view, const ScenarioDistractor& water,
                 std::size_t index, double time_s, std::uint64_t seed, double background_level) {
  const double radius_m = 0.5 * std::max(water.size_m, 0.1);
  const double area_m2 = std::numbers::pi * radius_m * radius_m;
  const int count = std::clamp(static_cast<int>(kFacetsPerM2 * area_m2), 4, kMaxFacets);
  cv::RNG own = syn::make_rng(seed, syn::Stream::distractor, index, 0x61);
  std::vector<syn::ImageDisc> discs;
  for (int k = 0; k < count; ++k) {
    const double r = radius_m * std::sqrt(own.uniform(0.0, 1.0));
    const double angle = own.uniform(0.0, kTwoPi);
    const double rate = water.ripple_hz * own.uniform(0.7, 1.4);
    const double phase = own.uniform(0.0, 1.0);
    const double level = own.uniform(0.4, 1.0);
    // A facet faces the sun for part of each ripple's cycle; which cycles
    // it glints in is its own draw per cycle.
    const double cycles = rate * time_s + phase;
    const auto cycle = static_cast<std::uint64_t>(std::floor(cycles));
    cv::RNG turn =
        syn::make_rng(seed, syn::Stream::distractor, index * 1000003ULL + k, cycle ^ 0x6117);
    if (turn.uniform(0.0, 1.0) > kGlintShare) continue;
    const double within = cycles - std::floor(cycles);
    const double glint = std::sin(std::numbers::pi * within);  // rises and fades in the cycle
    const Eigen::Vector3d at(water.x_m + r * std::cos(angle), water.y_m + r * std::sin(angle), 0.0);
    if (const auto disc =
            project_ball(view, at, 0.5 * kFacetM, water.glint_level * level * glint)) {
      discs.push_back(*disc);
    }
  }
  if (discs.empty()) return;
  const syn::IrBodyField field = syn::rasterise_ir_body(frame.size(), {}, 0.0, discs, kPsfSigmaPx);
  if (too_large(view, field)) return;
  const double transmittance =
      synthetic::band_transmittance(range_to(view, {water.x_m, water.y_m, 0.0}));
  add_field(frame, field, (kFlameCoreGrey - background_level) * transmittance);
}

}  // namespace

bool is_flickering_distractor(DistractorKind kind) {
  return kind == DistractorKind::exhaust || kind == DistractorKind::water_glint;
}

void draw_ir_fires(cv::Mat& frame, const CameraView& view, const std::vector<RenderedFire>& fires,
                   double time_s, std::uint64_t seed, double background_level) {
  for (const RenderedFire& fire : fires) {
    if (fire.intensity > 0.0) {
      draw_flame(frame, view, fire, time_s, seed, background_level);
    } else if (fire.residue_glow > 0.0) {
      draw_embers(frame, view, fire, time_s, seed, background_level);
    }
  }
}

void draw_ir_flickering_distractors(cv::Mat& frame, const CameraView& view,
                                    const std::vector<ScenarioDistractor>& distractors,
                                    double time_s, std::uint64_t seed, double background_level) {
  for (std::size_t i = 0; i < distractors.size(); ++i) {
    const ScenarioDistractor& d = distractors[i];
    if (d.kind == DistractorKind::exhaust) {
      draw_exhaust(frame, view, d, i, time_s, seed, background_level);
    } else if (d.kind == DistractorKind::water_glint) {
      draw_glints(frame, view, d, i, time_s, seed, background_level);
    }
  }
}

}  // namespace firetrack::sim::render
