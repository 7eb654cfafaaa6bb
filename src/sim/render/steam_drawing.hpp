#pragma once
// The plume of steam and smoke over a fire that the water falls on, in a
// visible frame: each puff a soft ball whose optical depth is the world's
// (physics::SteamPlume), white where it is condensed steam and grey where
// smoke, lit as the water is. Not drawn in the IR-filter frames: the
// 4.2-4.5 um band is the hot CO2's, water vapour absorbs outside it (2.7
// and 6.3 um), and the plume is barely warmer than the air
// (docs/simulator.md).

#include <opencv2/core.hpp>
#include <vector>

#include "camera_view.hpp"
#include "firetrack/sim/scene_renderer.hpp"

namespace firetrack::sim::render {

void draw_steam(cv::Mat& frame, const CameraView& view, const std::vector<RenderedSteamPuff>& puffs,
                const Sunlight& sun);

}  // namespace firetrack::sim::render
