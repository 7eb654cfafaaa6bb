#pragma once
// Chessboard photos with known truth: a flat board at a given pose seen by a
// pinhole camera with OpenCV's 5-coefficient distortion. Each pixel is traced
// back through the lens (cv::undistortPoints) onto the board's plane, so the
// distortion in the picture is exactly the model's.

#include <array>
#include <opencv2/core.hpp>

#include "firetrack/app/calibration/intrinsics.hpp"

namespace firetrack::testing_support {

struct SyntheticCamera {
  int width_px = 640;
  int height_px = 480;
  double fx_px = 600.0;
  double fy_px = 605.0;
  double cx_px = 322.0;
  double cy_px = 236.0;
  std::array<double, 5> distortion{-0.12, 0.05, 0.001, -0.0008, 0.0};  // k1 k2 p1 p2 k3

  cv::Matx33d matrix() const { return {fx_px, 0.0, cx_px, 0.0, fy_px, cy_px, 0.0, 0.0, 1.0}; }
};

// The board's pose in the camera frame, built from tilts about the board's
// centre so that it stays in view: tilt_x_deg about the camera's x axis,
// tilt_y_deg about y, roll_deg about the optical axis, centre at
// (shift_x_m, shift_y_m, distance_m).
struct BoardPose {
  double tilt_x_deg = 0.0;
  double tilt_y_deg = 0.0;
  double roll_deg = 0.0;
  double distance_m = 0.45;
  double shift_x_m = 0.0;
  double shift_y_m = 0.0;
};

// 8-bit grey photo: black and white squares, a white quiet zone one square
// wide round the board, a mid-grey scene behind.
cv::Mat render_chessboard(const SyntheticCamera& camera,
                          const app::calibration::ChessboardSpec& board, const BoardPose& pose);

// Ten well-spread poses, some reaching the corners: the usual commissioning
// set.
std::array<BoardPose, 10> standard_poses();

}  // namespace firetrack::testing_support
