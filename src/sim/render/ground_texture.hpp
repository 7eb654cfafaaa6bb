#pragma once
// The incident's ground, fixed in ground coordinates so that it moves
// correctly when the camera pans: a fine periodic detail tile (with its mip
// levels), a coarse non-periodic colour map that hides the tile's repeat,
// the IR background's map on the same grid, and a skyline of buildings.
// Built once per incident.

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace firetrack::sim::render {

struct GroundTextures {
  // Detail: grey factors (128 = 1) of a periodic tile; level k has
  // kDetailTilePx >> k texels of kDetailTexelM << k. All levels sit in one
  // atlas side by side from row 0, each followed by one wrapped row and
  // column, so that a bilinear read inside a level never needs to wrap.
  static constexpr int kDetailTilePx = 1024;
  static constexpr double kDetailTexelM = 0.05;
  static constexpr int kDetailLevels = 11;  // 1024 .. 1 texels
  cv::Mat detail_atlas;                     // CV_8U
  std::array<int, kDetailLevels> detail_level_x{};

  // Colour and large-scale brightness of the ground (BGR), and the IR
  // background's grey, on one grid centred on the robot's base.
  static constexpr int kMacroPx = 1024;
  static constexpr double kMacroTexelM = 0.5;
  cv::Mat macro_bgr;  // CV_8UC3
  cv::Mat ir_grey;    // CV_8U

  // Buildings on the horizon, per azimuth bin: the sine of the roofline's
  // elevation (0 for none) and the facade's colour (BGR).
  static constexpr int kSkylineBins = 720;
  std::vector<float> skyline_sin_elevation;
  std::vector<cv::Vec3f> skyline_colour;
};

GroundTextures make_ground_textures(double visible_level, double ir_level, std::uint64_t seed);

}  // namespace firetrack::sim::render
