// Distractors and fires: world positions and sizes in metres to the
// generator's image-space shapes.

#include "scene_objects.hpp"

#include <algorithm>
#include <cmath>

#include "firetrack/synthetic/drawing.hpp"
#include "ir_sources.hpp"

namespace firetrack::sim::render {
namespace {

namespace syn = synthetic::drawing;

// Nearer than this, an object would fill the view: not drawn.
constexpr double kMinDepthM = 0.5;
// A flame's core grey level in an IR frame at full intensity, and its
// frame-to-frame flicker (the generator's scale, 0..1).
constexpr double kFlamePeakGrey = 240.0;
constexpr double kFlameFlicker = 0.35;

synthetic::DistractorKind generator_kind(DistractorKind kind) {
  switch (kind) {
    case DistractorKind::sun_glare:
      return synthetic::DistractorKind::sun_glare;
    case DistractorKind::white_shirt:
      return synthetic::DistractorKind::white_shirt;
    case DistractorKind::car:
      return synthetic::DistractorKind::car;
    case DistractorKind::puddle:
      return synthetic::DistractorKind::puddle;
    case DistractorKind::hot_object:
    case DistractorKind::exhaust:  // the generator's casing, in visible frames
      return synthetic::DistractorKind::hot_object;
    case DistractorKind::water_glint:  // the water's surface, in visible frames
      return synthetic::DistractorKind::puddle;
  }
  return synthetic::DistractorKind::sun_glare;
}

// The height above the ground of the generator's sprite centre, as a share
// of the object's size: flat things lie on the ground, a person's centre is
// at mid-height, a car's (drawn 0.42 of its length tall) and a box's (0.6)
// at half theirs.
double centre_height_share(DistractorKind kind) {
  switch (kind) {
    case DistractorKind::sun_glare:
    case DistractorKind::puddle:
    case DistractorKind::water_glint:
      return 0.0;
    case DistractorKind::white_shirt:
      return 0.5;
    case DistractorKind::car:
      return 0.21;
    case DistractorKind::hot_object:
    case DistractorKind::exhaust:
      return 0.3;
  }
  return 0.0;
}

bool too_large(const CameraView& view, double size_px) {
  return size_px > 2.0 * std::max(view.size().width, view.size().height);
}

// The pan's near edge (see project_flame).
Eigen::Vector3d flame_base_point_m(const CameraView& view, const RenderedFire& fire) {
  Eigen::Vector2d toward = view.centre_m().head<2>() - fire.ground_m;
  const double distance = toward.norm();
  toward = distance > 1e-6 ? Eigen::Vector2d(toward / distance) : Eigen::Vector2d::Zero();
  const Eigen::Vector2d near = fire.ground_m + 0.5 * std::max(fire.diameter_m, 0.0) * toward;
  return {near.x(), near.y(), 0.0};
}

}  // namespace

std::optional<synthetic::Distractor> project_distractor(const CameraView& view,
                                                        const ScenarioDistractor& d) {
  const double size_m = std::max(d.size_m, 0.0);
  const std::optional<ImagePoint> centre =
      view.project({d.x_m, d.y_m, centre_height_share(d.kind) * size_m});
  if (!centre || centre->depth_m < kMinDepthM) {
    return std::nullopt;
  }
  const double size_px = size_m * view.focal_px() / centre->depth_m;
  if (too_large(view, size_px)) {
    return std::nullopt;
  }
  return synthetic::Distractor{generator_kind(d.kind), centre->pixel_px, size_px};
}

std::optional<synthetic::Flame> project_flame(const CameraView& view, const RenderedFire& fire) {
  const double intensity = std::clamp(fire.intensity, 0.0, 1.0);
  if (intensity <= 0.0) {
    return std::nullopt;
  }
  const Eigen::Vector3d base_m = flame_base_point_m(view, fire);
  const std::optional<ImagePoint> base = view.project(base_m);
  const std::optional<ImagePoint> centre =
      view.project({fire.ground_m.x(), fire.ground_m.y(), 0.0});
  if (!base || !centre || centre->depth_m < kMinDepthM) {
    return std::nullopt;
  }
  const double height_m = std::max(fire.flame_height_m, 0.0) * intensity;
  const std::optional<ImagePoint> top = view.project(base_m + Eigen::Vector3d(0.0, 0.0, height_m));
  const double height_px =
      top ? cv::norm(top->pixel_px - base->pixel_px) : height_m * view.focal_px() / base->depth_m;
  synthetic::Flame flame;
  flame.base_centre_px = base->pixel_px;
  flame.width_px = std::max(fire.diameter_m, 0.0) * view.focal_px() / centre->depth_m;
  flame.height_px = height_px;
  flame.peak_intensity = kFlamePeakGrey * (0.55 + 0.45 * intensity);
  flame.flicker = kFlameFlicker;
  if (too_large(view, std::max(flame.width_px, flame.height_px))) {
    return std::nullopt;
  }
  return flame;
}

void draw_visible_distractors(cv::Mat& frame, const CameraView& view,
                              const std::vector<ScenarioDistractor>& distractors,
                              std::uint64_t seed) {
  for (std::size_t i = 0; i < distractors.size(); ++i) {
    if (const auto d = project_distractor(view, distractors[i])) {
      syn::draw_visible_distractor(frame, *d, i, seed);
    }
  }
}

void draw_ir_distractors(cv::Mat& frame, const CameraView& view,
                         const std::vector<ScenarioDistractor>& distractors, std::uint64_t seed,
                         double background_level) {
  for (std::size_t i = 0; i < distractors.size(); ++i) {
    // Exhausts and glints flicker: drawn in 3-D (ir_sources.hpp).
    if (is_flickering_distractor(distractors[i].kind)) continue;
    if (const auto d = project_distractor(view, distractors[i])) {
      syn::draw_ir_distractor(frame, *d, i, seed, background_level);
    }
  }
}

void draw_visible_fires(cv::Mat& frame, const CameraView& view,
                        const std::vector<RenderedFire>& fires, std::uint64_t frame_index,
                        std::uint64_t seed) {
  for (const RenderedFire& fire : fires) {
    if (const auto flame = project_flame(view, fire)) {
      const syn::FlameFields fields =
          syn::render_flame(*flame, frame.size(), fire.index, frame_number(frame_index), seed);
      syn::draw_visible_flame(frame, *flame, fields);
    }
  }
}

}  // namespace firetrack::sim::render
