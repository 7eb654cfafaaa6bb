// The generator's entry points: compose a frame from its steady background,
// the distractors, the flames and (visible) the jet, then apply the sensor.

#include "firetrack/synthetic/synthetic_frames.hpp"

#include <utility>
#include <vector>

#include "firetrack/synthetic/drawing.hpp"
#include "firetrack/synthetic/flame_physics.hpp"

namespace firetrack::synthetic {

cv::Mat render_ir_frame(const IrScene& scene, int frame_index, std::uint64_t seed,
                        IrFrameTruth* truth) {
  if (scene.size.width <= 0 || scene.size.height <= 0) {
    if (truth != nullptr) {
      truth->flames.assign(scene.flames.size(), FlameTruth{});
    }
    return cv::Mat(0, 0, CV_8UC1);
  }
  cv::Mat frame = drawing::ir_background(scene.size, scene.background_level, seed).clone();
  for (std::size_t i = 0; i < scene.distractors.size(); ++i) {
    drawing::draw_ir_distractor(frame, scene.distractors[i], i, seed, scene.background_level);
  }
  if (truth != nullptr) {
    truth->flames.clear();
  }
  for (std::size_t i = 0; i < scene.flames.size(); ++i) {
    const Flame& flame = scene.flames[i];
    const drawing::FlameFields fields =
        drawing::render_flame(flame, scene.size, i, frame_index, seed);
    if (!fields.roi.empty()) {
      const double transmittance = flame.range_m > 0.0 ? band_transmittance(flame.range_m) : 1.0;
      const double amplitude =
          (flame.peak_intensity - scene.background_level) * fields.brightness * transmittance;
      drawing::add_grey(frame, fields.roi, fields.intensity, static_cast<float>(amplitude));
    }
    if (truth != nullptr) {
      truth->flames.push_back({flame.base_centre_px, fields.bbox_px, fields.height_px});
    }
  }
  drawing::apply_imaging(frame, scene.imaging, frame_index, seed);
  return frame;
}

cv::Mat render_visible_frame(const VisibleScene& scene, int frame_index, std::uint64_t seed,
                             VisibleFrameTruth* truth) {
  if (scene.size.width <= 0 || scene.size.height <= 0) {
    if (truth != nullptr) {
      *truth = VisibleFrameTruth{};
    }
    return cv::Mat(0, 0, CV_8UC3);
  }
  cv::Mat frame = drawing::visible_ground(scene.size, scene.ground_level, seed).clone();
  for (std::size_t i = 0; i < scene.distractors.size(); ++i) {
    drawing::draw_visible_distractor(frame, scene.distractors[i], i, seed);
  }
  for (std::size_t i = 0; i < scene.flames.size(); ++i) {
    const drawing::FlameFields fields =
        drawing::render_flame(scene.flames[i], scene.size, i, frame_index, seed);
    drawing::draw_visible_flame(frame, scene.flames[i], fields);
  }
  std::vector<cv::Point2d> centreline;
  if (scene.has_jet) {
    drawing::draw_jet(frame, scene.jet, frame_index, seed,
                      truth != nullptr ? &centreline : nullptr);
  }
  if (truth != nullptr) {
    truth->has_jet = scene.has_jet;
    truth->landing_px = scene.has_jet ? scene.jet.landing_px : cv::Point2d();
    truth->jet_centreline_px = std::move(centreline);
  }
  drawing::apply_imaging(frame, scene.imaging, frame_index, seed);
  return frame;
}

}  // namespace firetrack::synthetic
