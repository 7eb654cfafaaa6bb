#pragma once
// The camera the geometry tests share: 1280x720, fx = fy = 1111 px
// (a 4 mm lens on 3.6 um pixels), principal point at the image centre.

#include "firetrack/geometry/camera_model.hpp"

namespace firetrack::geometry::test {

inline CameraIntrinsics test_intrinsics(const Distortion& distortion = {}) {
  CameraIntrinsics in;
  in.fx_px = 1111.0;
  in.fy_px = 1111.0;
  in.cx_px = 639.5;
  in.cy_px = 359.5;
  in.width_px = 1280;
  in.height_px = 720;
  in.distortion = distortion;
  return in;
}

}  // namespace firetrack::geometry::test
