#pragma once
// The ground and sky as the camera sees them this frame: each pixel's ray
// cast onto the ground plane and the incident's textures read there. Fine
// detail at full resolution (its mip level chosen by the pixel's footprint
// on the ground), colour, haze and sky on a coarse grid scaled up.

#include <opencv2/core.hpp>
#include <vector>

#include "camera_view.hpp"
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
};

// CV_8UC3; `out` must already have the camera's size.
void render_visible_ground(const CameraView& view, const GroundTextures& textures,
                           double ground_level, GroundBuffers& buffers, cv::Mat& out);
// CV_8UC1.
void render_ir_ground(const CameraView& view, const GroundTextures& textures,
                      double background_level, GroundBuffers& buffers, cv::Mat& out);

}  // namespace firetrack::sim::render
