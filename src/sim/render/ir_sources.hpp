#pragma once
// What glows in the 4.2-4.5 um band, drawn in 3-D through the true camera:
// the fires as stacks of puffs over their burning areas (leaning in the
// wind, pulsing at their puffing frequency, dimmed by the band's absorption
// along the line of sight, filling small pixels only in part), the embers of
// fires that are out, and the hot, flickering distractors (an exhaust and
// its plume, sun glints on rippling water). docs/simulator.md, "Flames in
// the IR band", gives the physics and its sources.

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "camera_view.hpp"
#include "firetrack/sim/scene_renderer.hpp"

namespace firetrack::sim::render {

// The grey level a flame's core reaches at full intensity next to the
// camera (the sensor's gain is set so a flame nearly saturates it).
inline constexpr double kFlameCoreGrey = 240.0;

void draw_ir_fires(cv::Mat& frame, const CameraView& view, const std::vector<RenderedFire>& fires,
                   double time_s, std::uint64_t seed, double background_level);

// The exhausts and water glints among the distractors (the others are the
// generator's sprites, scene_objects.hpp).
void draw_ir_flickering_distractors(cv::Mat& frame, const CameraView& view,
                                    const std::vector<ScenarioDistractor>& distractors,
                                    double time_s, std::uint64_t seed, double background_level);

bool is_flickering_distractor(DistractorKind kind);

}  // namespace firetrack::sim::render
