#include "synthetic_chessboard.hpp"

#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace firetrack::testing_support {

namespace {

constexpr int kTexturePxPerSquare = 48;
constexpr unsigned char kBlack = 20;
constexpr unsigned char kWhite = 235;
constexpr unsigned char kScene = 110;

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

cv::Matx33d rotation_x(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {1, 0, 0, 0, c, -s, 0, s, c};
}
cv::Matx33d rotation_y(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c, 0, s, 0, 1, 0, -s, 0, c};
}
cv::Matx33d rotation_z(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}

// The board with its quiet zone; texture (0, 0) is the board point
// (-2 squares, -2 squares): one quiet square, then the first board square.
cv::Mat board_texture(const app::calibration::ChessboardSpec& board) {
  const int columns = board.inner_columns + 3;
  const int rows = board.inner_rows + 3;
  cv::Mat texture(rows * kTexturePxPerSquare, columns * kTexturePxPerSquare, CV_8U, kWhite);
  for (int j = 1; j < rows - 1; ++j) {
    for (int i = 1; i < columns - 1; ++i) {
      if ((i + j) % 2 == 0) {
        texture(cv::Rect(i * kTexturePxPerSquare, j * kTexturePxPerSquare, kTexturePxPerSquare,
                         kTexturePxPerSquare))
            .setTo(kBlack);
      }
    }
  }
  return texture;
}

}  // namespace

cv::Mat render_chessboard(const SyntheticCamera& camera,
                          const app::calibration::ChessboardSpec& board, const BoardPose& pose) {
  const double s = board.square_m;
  const cv::Vec3d centre_board((board.inner_columns - 1) * s / 2.0,
                               (board.inner_rows - 1) * s / 2.0, 0.0);
  const cv::Matx33d rotation = rotation_z(radians(pose.roll_deg)) *
                               rotation_y(radians(pose.tilt_y_deg)) *
                               rotation_x(radians(pose.tilt_x_deg));
  const cv::Vec3d translation =
      cv::Vec3d(pose.shift_x_m, pose.shift_y_m, pose.distance_m) - rotation * centre_board;
  // Board (X, Y, 1) -> camera ray: columns r1, r2, t.
  const cv::Matx33d board_to_ray(rotation(0, 0), rotation(0, 1), translation[0], rotation(1, 0),
                                 rotation(1, 1), translation[1], rotation(2, 0), rotation(2, 1),
                                 translation[2]);
  const cv::Matx33d ray_to_board = board_to_ray.inv();

  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<std::size_t>(camera.width_px * camera.height_px));
  for (int v = 0; v < camera.height_px; ++v) {
    for (int u = 0; u < camera.width_px; ++u) pixels.emplace_back(float(u), float(v));
  }
  std::vector<cv::Point2f> rays;
  cv::undistortPoints(pixels, rays, camera.matrix(), camera.distortion, cv::noArray(),
                      cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-10));

  cv::Mat map_x(camera.height_px, camera.width_px, CV_32F);
  cv::Mat map_y(camera.height_px, camera.width_px, CV_32F);
  const double texture_px_per_m = kTexturePxPerSquare / s;
  for (int v = 0; v < camera.height_px; ++v) {
    for (int u = 0; u < camera.width_px; ++u) {
      const cv::Point2f& ray = rays[static_cast<std::size_t>(v * camera.width_px + u)];
      const cv::Vec3d point = ray_to_board * cv::Vec3d(ray.x, ray.y, 1.0);
      const double x_m = point[0] / point[2];
      const double y_m = point[1] / point[2];
      // Texture pixel centres sit half a pixel in from their corners.
      map_x.at<float>(v, u) = static_cast<float>((x_m + 2.0 * s) * texture_px_per_m - 0.5);
      map_y.at<float>(v, u) = static_cast<float>((y_m + 2.0 * s) * texture_px_per_m - 0.5);
    }
  }
  cv::Mat image;
  cv::remap(board_texture(board), image, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar(kScene));
  return image;
}

std::array<BoardPose, 10> standard_poses() {
  return {{
      {0.0, 0.0, 0.0, 0.50, 0.0, 0.0},
      {25.0, 0.0, 3.0, 0.48, 0.01, -0.01},
      {-25.0, 0.0, -4.0, 0.48, -0.01, 0.01},
      {0.0, 28.0, 5.0, 0.50, 0.02, 0.0},
      {0.0, -28.0, -2.0, 0.50, -0.02, 0.0},
      {18.0, 18.0, 10.0, 0.46, 0.0, 0.02},
      {-18.0, -20.0, -8.0, 0.46, 0.0, -0.02},
      {15.0, -20.0, 20.0, 0.42, 0.03, 0.02},
      {10.0, 10.0, 0.0, 0.55, 0.09, 0.06},
      {-10.0, -10.0, 0.0, 0.55, -0.09, -0.06},
  }};
}

}  // namespace firetrack::testing_support
