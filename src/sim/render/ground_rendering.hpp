#pragma once
// The ground and sky as the camera sees them this frame: each pixel's ray
// cast onto the ground plane and the incident's textures read there. Fine
// detail at full resolution (its mip level chosen by the pixel's footprint
// on the ground), colour, haze and sky on a coarse grid scaled up.

#include <opencv2/core.hpp>
#include <vector>

#include "camera_view.hpp"
#include "firetrack/sim/scene_renderer.hpp"
#include "ground_texture.hpp"

namespace firetrack::sim::render {

// Working buffers, reused from frame to frame.
struct GroundBuffers {
  cv::Mat map_xy, map_fraction;  // full resolution: detail atlas coordinates (fixed point)
  cv::Mat detail, detail_bgr;    // full resolution
  cv::Mat low_map_x, low_map_y;  // coarse grid: macro texture coordinates
  cv::Mat low_bgr, low_grey;
  cv::Mat upscaled;
  struct LowRay {
    float haze = 0.0F;  // 0 (clear) .. 1 (the horizon's haze); -1 for sky
    float sin_elevation = 0.0F;
    int azimuth_bin = 0;
  };
  std::vector<LowRay> low_rays;
  cv::Mat low_wet_x, low_wet_y, low_wet, wet;  // the wet ground's map, read on the coarse grid
};

// CV_8UC3; `out` must already have the camera's size.
void render_visible_ground(const CameraView& view, const GroundTextures& textures,
                           double ground_level, GroundBuffers& buffers, cv::Mat& out);
// Wet ground reflects less: Lekner and Dorf ("Why some things are darker
// when wet", Applied Optics 27(7), 1278-1280, 1988) explain it by the water
// film's internal reflection; 0.65 of the dry brightness is taken here,
// within the darkening they discuss for soils and fabrics.
constexpr double kWetGroundBrightness = 0.65;

// The ground darkened where it is wet: each pixel's brightness times 1 -
// (1 - wet_brightness) * wetness, the wetness read from the map where the
// pixel's ray meets the ground. Right after render_visible_ground, whose
// coarse grid it reads from `buffers`.
void darken_wet_ground(const RenderedWetGround& wet, double wet_brightness, GroundBuffers& buffers,
                       cv::Mat& out);
// CV_8UC1.
void render_ir_ground(const CameraView& view, const GroundTextures& textures,
                      double background_level, GroundBuffers& buffers, cv::Mat& out);

}  // namespace firetrack::sim::render
