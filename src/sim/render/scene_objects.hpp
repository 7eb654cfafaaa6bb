#pragma once
// Distractors and fires placed on the ground, projected through the true
// camera, and drawn with the synthetic generator's shapes at the projected
// position and size.

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "camera_view.hpp"
#include "firetrack/sim/scene_renderer.hpp"
#include "firetrack/synthetic/synthetic_frames.hpp"

namespace firetrack::sim::render {

// The generator takes an int frame index; ours counts from 0 up.
inline int frame_number(std::uint64_t frame_index) {
  return static_cast<int>(frame_index & 0x7FFFFFFFU);
}

std::optional<synthetic::Distractor> project_distractor(const CameraView& view,
                                                        const ScenarioDistractor& distractor);

// The flame's base is the near edge of its pan (the pan's point nearest the
// camera, horizontally): with the camera looking down at the ground, the
// nearest point of the burning disc is the lowest point of the flame in the
// image. Its width is the pan's diameter, its height flame_height_m scaled
// by the fire's intensity, both projected.
std::optional<synthetic::Flame> project_flame(const CameraView& view, const RenderedFire& fire);

void draw_visible_distractors(cv::Mat& frame, const CameraView& view,
                              const std::vector<ScenarioDistractor>& distractors,
                              std::uint64_t seed);
void draw_ir_distractors(cv::Mat& frame, const CameraView& view,
                         const std::vector<ScenarioDistractor>& distractors, std::uint64_t seed,
                         double background_level);
void draw_visible_fires(cv::Mat& frame, const CameraView& view,
                        const std::vector<RenderedFire>& fires, std::uint64_t frame_index,
                        std::uint64_t seed);
}  // namespace firetrack::sim::render
