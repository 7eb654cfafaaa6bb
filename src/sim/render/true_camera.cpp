// The true camera: the pose by the simulator's own rotations, the lens by
// OpenCV. Nothing here calls the controller's kinematics, camera model or
// localiser.

#include "firetrack/sim/true_camera.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>

namespace firetrack::sim {
namespace {

// Points nearer than this in front of the lens are not in view, m.
constexpr double kNearM = 1e-6;
// A ray meets the ground only when it descends by at least this share of
// its length (the point then lies within a million camera heights).
constexpr double kMinDescent = 1e-6;
// Undistortion comes back to its pixel within this, or the pixel lies
// where the lens's polynomial has no inverse.
constexpr double kRoundTripPx = 1e-3;
// Undistorting, and checking that a projection is truly in view.
const cv::TermCriteria kUndistortCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100,
                                          1e-14);
constexpr double kFoldTolerance = 1e-6;

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

Eigen::Matrix3d about(const Eigen::Vector3d& axis, double angle_deg) {
  return Eigen::AngleAxisd(radians(angle_deg), axis).toRotationMatrix();
}

cv::Mat distortion_of(const TrueLens& lens) { return cv::Mat(lens.distortion, true).reshape(1, 1); }

bool on_sensor(const TrueLens& lens, const cv::Point2d& pixel) {
  return pixel.x >= -0.5 && pixel.x < lens.size.width - 0.5 && pixel.y >= -0.5 &&
         pixel.y < lens.size.height - 0.5;
}

}  // namespace

TrueRobot robot_as_believed(const geometry::RobotGeometry& believed) {
  TrueRobot robot;
  robot.height_m = believed.height_m;
  robot.link_m = believed.link_m;
  robot.joint1_zero_deg = believed.joint1_zero_offset_deg;
  robot.joint2_zero_deg = believed.joint2_zero_offset_deg;
  robot.camera_offset_m = believed.camera_mount.offset_m;
  robot.camera_roll_deg = believed.camera_mount.roll_deg;
  robot.camera_pitch_deg = believed.camera_mount.pitch_deg;
  robot.camera_yaw_deg = believed.camera_mount.yaw_deg;
  return robot;
}

TrueRobot true_robot(const Scenario& scenario, const geometry::RobotGeometry& believed) {
  TrueRobot robot = robot_as_believed(believed);
  robot.height_m = scenario.robot.height_m;
  robot.link_m = scenario.robot.link_m;
  robot.joint1_zero_deg += scenario.robot.theta1_zero_error_deg;
  robot.joint2_zero_deg += scenario.robot.theta2_zero_error_deg;
  robot.camera_roll_deg += scenario.camera.mount_error_deg[0];
  robot.camera_pitch_deg += scenario.camera.mount_error_deg[1];
  robot.camera_yaw_deg += scenario.camera.mount_error_deg[2];
  return robot;
}

TrueLens true_lens(const ScenarioCamera& camera) {
  TrueLens lens;
  lens.size = cv::Size(camera.width, camera.height);
  const double focal_px = 0.5 * camera.width / std::tan(radians(0.5 * camera.hfov_deg));
  lens.camera_matrix = cv::Matx33d(focal_px, 0.0, 0.5 * (camera.width - 1), 0.0, focal_px,
                                   0.5 * (camera.height - 1), 0.0, 0.0, 1.0);
  lens.distortion = camera.distortion;
  return lens;
}

TrueLens lens_of(const geometry::CameraIntrinsics& intrinsics) {
  TrueLens lens;
  lens.size = cv::Size(intrinsics.width_px, intrinsics.height_px);
  lens.camera_matrix = cv::Matx33d(intrinsics.fx_px, 0.0, intrinsics.cx_px, 0.0, intrinsics.fy_px,
                                   intrinsics.cy_px, 0.0, 0.0, 1.0);
  const geometry::Distortion& d = intrinsics.distortion;
  lens.distortion = {d.k1, d.k2, d.p1, d.p2, d.k3};
  return lens;
}

TrueCamera::TrueCamera(const TrueRobot& robot, const TrueLens& lens)
    : robot_(robot),
      lens_(lens),
      nozzle_from_camera_(about(Eigen::Vector3d::UnitY(), robot.camera_yaw_deg) *
                          about(Eigen::Vector3d::UnitX(), robot.camera_pitch_deg) *
                          about(Eigen::Vector3d::UnitZ(), robot.camera_roll_deg)) {}

TruePose TrueCamera::pose(const geometry::JointAngles& joints) const {
  // The nozzle straight down with joint 1 at zero has its x axis along -y
  // of the world (to the right seen from above, facing +x), its y axis
  // along -x and its z axis down: a half turn about x, then a quarter turn
  // back about z. Joint 2 swings it up about the world's y (the nozzle's
  // x), joint 1 turns it all about the vertical.
  const Eigen::Matrix3d straight_down =
      about(Eigen::Vector3d::UnitZ(), -90.0) * about(Eigen::Vector3d::UnitX(), 180.0);
  const Eigen::Matrix3d world_from_nozzle =
      about(Eigen::Vector3d::UnitZ(), joints.theta1_deg + robot_.joint1_zero_deg) *
      about(Eigen::Vector3d::UnitY(), -(joints.theta2_deg + robot_.joint2_zero_deg)) *
      straight_down;
  const Eigen::Vector3d outlet_m =
      Eigen::Vector3d(0.0, 0.0, robot_.height_m) + robot_.link_m * world_from_nozzle.col(2);
  TruePose pose;
  pose.world_from_camera = world_from_nozzle * nozzle_from_camera_;
  pose.centre_m = outlet_m + world_from_nozzle * robot_.camera_offset_m;
  return pose;
}

void TrueCamera::pixels_from_normalised(const std::vector<cv::Point3d>& rays,
                                        std::vector<cv::Point2d>& pixels) const {
  if (rays.empty()) {
    pixels.clear();
    return;
  }
  const cv::Vec3d no_turn(0.0, 0.0, 0.0);
  const cv::Vec3d no_shift(0.0, 0.0, 0.0);
  cv::projectPoints(rays, no_turn, no_shift, lens_.camera_matrix, distortion_of(lens_), pixels);
}

std::optional<Eigen::Vector2d> TrueCamera::normalised_from_pixel(
    const Eigen::Vector2d& pixel_px) const {
  const std::vector<cv::Point2d> pixel{{pixel_px.x(), pixel_px.y()}};
  std::vector<cv::Point2d> normalised;
  cv::undistortPoints(pixel, normalised, lens_.camera_matrix, distortion_of(lens_), cv::noArray(),
                      cv::noArray(), kUndistortCriteria);
  const cv::Point2d n = normalised.at(0);
  if (!std::isfinite(n.x) || !std::isfinite(n.y)) return std::nullopt;
  std::vector<cv::Point2d> back;
  pixels_from_normalised({{n.x, n.y, 1.0}}, back);
  if (cv::norm(back.at(0) - pixel[0]) > kRoundTripPx) return std::nullopt;
  return Eigen::Vector2d(n.x, n.y);
}

std::optional<Eigen::Vector2d> TrueCamera::pixel_from_world(
    const Eigen::Vector3d& point_m, const geometry::JointAngles& joints) const {
  const TruePose at = pose(joints);
  const Eigen::Vector3d in_camera = at.world_from_camera.transpose() * (point_m - at.centre_m);
  if (!(in_camera.z() > kNearM)) return std::nullopt;
  // OpenCV projects the world point through the pose (as a rotation vector
  // and a translation) and the lens.
  const Eigen::Matrix3d camera_from_world = at.world_from_camera.transpose();
  cv::Matx33d rotation;
  for (int row = 0; row < 3; ++row) {
    for (int column = 0; column < 3; ++column)
      rotation(row, column) = camera_from_world(row, column);
  }
  cv::Vec3d rotation_vector;
  cv::Rodrigues(rotation, rotation_vector);
  const Eigen::Vector3d shift = -(camera_from_world * at.centre_m);
  const std::vector<cv::Point3d> world{{point_m.x(), point_m.y(), point_m.z()}};
  std::vector<cv::Point2d> pixel;
  cv::projectPoints(world, rotation_vector, cv::Vec3d(shift.x(), shift.y(), shift.z()),
                    lens_.camera_matrix, distortion_of(lens_), pixel);
  if (!on_sensor(lens_, pixel.at(0))) return std::nullopt;
  // Far outside the field the polynomial folds points back onto the
  // sensor: in view only where undistorting the pixel gives the point back.
  const Eigen::Vector2d normalised(in_camera.x() / in_camera.z(), in_camera.y() / in_camera.z());
  const std::optional<Eigen::Vector2d> back = normalised_from_pixel({pixel.at(0).x, pixel.at(0).y});
  if (!back || (*back - normalised).norm() > kFoldTolerance * (1.0 + normalised.norm())) {
    return std::nullopt;
  }
  return Eigen::Vector2d(pixel.at(0).x, pixel.at(0).y);
}

std::optional<Eigen::Vector2d> TrueCamera::ground_from_pixel(
    const Eigen::Vector2d& pixel_px, const geometry::JointAngles& joints) const {
  const std::optional<Eigen::Vector2d> normalised = normalised_from_pixel(pixel_px);
  if (!normalised) return std::nullopt;
  const TruePose at = pose(joints);
  if (!(at.centre_m.z() > 0.0)) return std::nullopt;
  const Eigen::Vector3d ray =
      at.world_from_camera * Eigen::Vector3d(normalised->x(), normalised->y(), 1.0);
  if (!(-ray.z() > kMinDescent * ray.norm())) return std::nullopt;
  const Eigen::Vector3d ground = at.centre_m + (at.centre_m.z() / -ray.z()) * ray;
  return Eigen::Vector2d(ground.x(), ground.y());
}

}  // namespace firetrack::sim
