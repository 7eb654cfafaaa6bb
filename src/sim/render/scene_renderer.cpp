// The renderer's entry points: compose a frame from the ground, the
// distractors, the fires and (visible) the jet, then add the sensor's noise.

#include "firetrack/sim/scene_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <utility>

#include "camera_chain.hpp"
#include "camera_view.hpp"
#include "ground_rendering.hpp"
#include "ground_texture.hpp"
#include "ir_sources.hpp"
#include "jet_drawing.hpp"
#include "scene_light.hpp"
#include "scene_objects.hpp"
#include "sensor_noise.hpp"
#include "steam_drawing.hpp"

namespace firetrack::sim {
namespace {

// The three kinds of frame draw independent sensor noise.
enum class NoiseTag : std::uint64_t { visible = 0x7153, ir = 0x1A5, filter_moving = 0xF17 };

// The filter's travel smears the frame by this share of its width.
constexpr double kFilterSmearShare = 0.06;

}  // namespace

struct SceneRenderer::Impl {
  explicit Impl(const RenderSettings& settings)
      : noise(settings.noise_sigma),
        lighting(settings.light, settings.illuminator_range_m, settings.noise_sigma) {}

  render::SensorNoise noise;
  render::SceneLighting lighting;
  std::vector<ScenarioDistractor> distractors;
  render::GroundTextures textures;
  render::RayMap rays;
  render::GroundBuffers ground;
  render::JetWorkspace jet_workspace;
  render::CameraChainStage chain;
  cv::Point2d image_velocity_px_per_s;
  cv::Mat visible_scratch;
  cv::Mat ir_scratch;
  cv::Mat ir_bgr;

  render::CameraView view_of(const RenderedView& view, cv::Size size) {
    if (view.camera == nullptr) {
      throw std::invalid_argument("SceneRenderer: the view has no true camera");
    }
    const TrueLens& lens = view.camera->lens();
    if (lens.size != size) {
      throw std::invalid_argument(
          "SceneRenderer: the true camera's image size differs from the render size");
    }
    if (!rays.matches(lens)) {
      render::build_ray_map(*view.camera, rays);
    }
    return render::CameraView(*view.camera, view.joints, rays);
  }

  // The frames without the sensor's noise.
  void compose_visible(const RenderSettings& settings, const RenderedView& view,
                       const std::vector<RenderedFire>& fires, const RenderedJet& jet,
                       std::uint64_t frame_index, cv::Mat& out) {
    const render::CameraView camera = view_of(view, settings.size);
    out.create(settings.size, CV_8UC3);
    render::render_visible_ground(camera, textures, settings.visible_ground_level, ground, out);
    render::darken_wet_ground(jet.wet_ground, render::kWetGroundBrightness, ground, out);
    render::draw_visible_distractors(out, camera, distractors, settings.seed);
    if (lighting.changes_frames()) {
      // What the light falls on is lit and exposed; the flames give their
      // own light, so they are drawn after.
      render::draw_water_jet(out, camera, jet, settings.sun, settings.footprint_splash, frame_index,
                             settings.seed, jet_workspace);
      if (settings.steam_plume) render::draw_steam(out, camera, jet.steam, settings.sun);
      lighting.light_and_expose(out, camera, fires, view.illuminator_on);
      render::draw_visible_fires(out, camera, fires, frame_index, settings.seed);
      image_velocity_px_per_s = render::image_velocity_px_per_s(camera, view);
      return;
    }
    render::draw_visible_fires(out, camera, fires, frame_index, settings.seed);
    render::draw_water_jet(out, camera, jet, settings.sun, settings.footprint_splash, frame_index,
                           settings.seed, jet_workspace);
    if (settings.steam_plume) render::draw_steam(out, camera, jet.steam, settings.sun);
    image_velocity_px_per_s = render::image_velocity_px_per_s(camera, view);
  }

  const render::SensorNoise& visible_noise() const {
    return lighting.changes_frames() ? lighting.noise() : noise;
  }

  void compose_ir(const RenderSettings& settings, const RenderedView& view,
                  const std::vector<RenderedFire>& fires, std::uint64_t frame_index, cv::Mat& out) {
    const render::CameraView camera = view_of(view, settings.size);
    out.create(settings.size, CV_8UC1);
    render::render_ir_ground(camera, textures, settings.ir_background_level, ground, out);
    render::draw_ir_distractors(out, camera, distractors, settings.seed,
                                settings.ir_background_level);
    const double time_s = static_cast<double>(frame_index) / std::max(settings.frame_rate_hz, 1.0);
    render::draw_ir_flickering_distractors(out, camera, distractors, time_s, settings.seed,
                                           settings.ir_background_level);
    render::draw_ir_fires(out, camera, fires, time_s, settings.seed, settings.ir_background_level);
  }
};

SceneRenderer::SceneRenderer(const RenderSettings& settings,
                             std::vector<ScenarioDistractor> distractors)
    : settings_(settings), impl_(std::make_unique<Impl>(settings)) {
  impl_->distractors = std::move(distractors);
  impl_->textures = render::make_ground_textures(settings_.visible_ground_level,
                                                 settings_.ir_background_level, settings_.seed);
}

SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::set_scene(const RenderSettings& settings,
                              std::vector<ScenarioDistractor> distractors) {
  settings_ = settings;
  impl_->noise = render::SensorNoise(settings.noise_sigma);
  impl_->distractors = std::move(distractors);
  impl_->textures = render::make_ground_textures(settings_.visible_ground_level,
                                                 settings_.ir_background_level, settings_.seed);
}

void SceneRenderer::render_visible(const RenderedView& view, const std::vector<RenderedFire>& fires,
                                   const RenderedJet& jet, std::uint64_t frame_index,
                                   cv::Mat& out) {
  impl_->compose_visible(settings_, view, fires, jet, frame_index, out);
  impl_->chain.apply_motion(out, settings_.chain, impl_->image_velocity_px_per_s);
  impl_->chain.apply_exposure(out, settings_.chain);
  impl_->visible_noise().apply(out, settings_.seed ^ static_cast<std::uint64_t>(NoiseTag::visible),
                               frame_index);
  impl_->chain.apply_compression(out, settings_.chain);
}

void SceneRenderer::render_ir(const RenderedView& view, const std::vector<RenderedFire>& fires,
                              std::uint64_t frame_index, cv::Mat& out) {
  impl_->compose_ir(settings_, view, fires, frame_index, out);
  impl_->noise.apply(out, settings_.seed ^ static_cast<std::uint64_t>(NoiseTag::ir), frame_index);
}

void SceneRenderer::render_filter_moving(const RenderedView& view,
                                         const std::vector<RenderedFire>& fires,
                                         const RenderedJet& jet, std::uint64_t frame_index,
                                         double progress, cv::Mat& out) {
  // Both renderings without their noise, mixed by how far the filter has
  // travelled (0: the IR filter in, 1: out), smeared by its motion, then
  // one frame's noise.
  impl_->compose_visible(settings_, view, fires, jet, frame_index, impl_->visible_scratch);
  impl_->compose_ir(settings_, view, fires, frame_index, impl_->ir_scratch);
  cv::cvtColor(impl_->ir_scratch, impl_->ir_bgr, cv::COLOR_GRAY2BGR);
  const double p = std::clamp(progress, 0.0, 1.0);
  cv::addWeighted(impl_->ir_bgr, 1.0 - p, impl_->visible_scratch, p, 0.0, out);
  const int smear = std::max(3, static_cast<int>(kFilterSmearShare * settings_.size.width) | 1);
  cv::blur(out, out, cv::Size(smear, 3), cv::Point(-1, -1), cv::BORDER_REPLICATE);
  impl_->noise.apply(out, settings_.seed ^ static_cast<std::uint64_t>(NoiseTag::filter_moving),
                     frame_index);
}

}  // namespace firetrack::sim
