#pragma once
// Installation calibration: from surveyed ground markers seen at recorded
// joint angles, the robot's height H, both joints' zero offsets and the
// camera's mounting rotation, by least squares on the reprojection error
// (the same chain GroundLocaliser uses, so the result is what the
// controller will compute with).

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "firetrack/geometry/camera_model.hpp"
#include "firetrack/geometry/kinematics.hpp"

namespace firetrack::geometry {

// One sighting: a marker's surveyed ground point seen at a pixel while the
// joints read the given angles.
struct InstallObservation {
  std::string marker;
  Eigen::Vector2d ground_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d pixel_px = Eigen::Vector2d::Zero();
  JointAngles joints;
};

// The unknowns, in this order everywhere (parameter vectors, held flags,
// standard deviations).
enum class InstallParameter {
  height,
  joint1_zero_offset,
  joint2_zero_offset,
  mount_roll,
  mount_pitch,
  mount_yaw
};
constexpr int kInstallParameterCount = 6;
// "height_m", "joint1_zero_offset_deg", ... as the config spells them.
const char* install_parameter_name(InstallParameter parameter);

struct InstallOptions {
  // Refuse where the RMS reprojection residual exceeds this.
  double max_rms_px = 3.0;
  // The pixel noise the standard deviations and the determinability test
  // assume (a detected marker's centre is good to about this).
  double pixel_noise_px = 0.5;
  // A parameter counts as determined where its standard deviation under
  // that noise stays below these (metres for H, degrees for the angles):
  // a test for a set that cannot fix it at all, not a precision target.
  double max_height_sd_m = 0.05;
  double max_angle_sd_deg = 0.1;
  // Parameters kept at the believed value instead of estimated. The camera
  // sees only the sum of joint 2's zero offset and the mount pitch (both
  // turn the view about the same horizontal axis; only the 0.6 m lever arm
  // tells them apart, far below a pixel at 25 m), so one of them is held:
  // by default the mount pitch, and joint 2's offset absorbs the sum.
  std::array<bool, kInstallParameterCount> held{false, false, false, false, true, false};
  int max_iterations = 100;
};

struct MarkerResidual {
  std::string marker;
  Eigen::Vector2d ground_m = Eigen::Vector2d::Zero();
  int observations = 0;
  double rms_px = 0.0;  // over this marker's observations, both axes together
  double max_px = 0.0;  // the largest single observation's residual length
};

enum class InstallVerdict {
  accepted,
  too_few_observations,  // fewer than 3 markers or fewer residuals than unknowns
  markers_collinear,     // all markers on one line
  single_pose,           // every observation at one pair of joint angles
  not_determined,        // a parameter's standard deviation is too large
  marker_not_visible,    // behind the camera at the believed or estimated geometry
  residuals_too_large,
  did_not_converge,
};
const char* install_verdict_name(InstallVerdict verdict);

// Why a set was refused, as facts rather than sentences: the application
// phrases them for the person commissioning (app/calibration/install.hpp),
// and tests can check the facts themselves. One alternative per cause.
namespace install_refusal {
struct NoObservations {};
struct TooFewMarkers {
  int distinct_markers = 0;  // at least 3, not all on one line, are needed
};
struct TooFewResiduals {
  int observations = 0;  // each gives two residuals
  int unknowns = 0;
};
struct MarkersCollinear {
  int markers = 0;
  double spread_across_m = 0.0;  // the markers' spread across their best line
};
struct SinglePose {};  // every sighting at one pair of joint angles
struct NoiseNotPositive {
  double pixel_noise_px = 0.0;
  double max_rms_px = 0.0;
};
struct NotDetermined {
  InstallParameter parameter = InstallParameter::height;
  double pixel_noise_px = 0.0;
  // Under that noise; infinite where the set cannot fix it at all.
  double standard_deviation = 0.0;  // m for the height, deg for the angles
  double limit = 0.0;               // same unit
  // The parameter it is most entangled with, where the correlation is
  // above 0.9.
  std::optional<InstallParameter> trades_off_with;
  double correlation = 0.0;
};
struct MarkerBehindCamera {
  std::string marker;
  JointAngles joints;
};
struct MarkerAtViewEdge {};
struct DidNotConverge {
  int iterations = 0;
};
struct ResidualsTooLarge {
  double rms_px = 0.0;
  double max_rms_px = 0.0;
  // Markers whose removal alone brings the rest within the limit (none
  // where no single one does).
  std::vector<std::string> suspects;
  // The markers over the limit, worst first (at least the worst one).
  std::vector<MarkerResidual> worst;
};
}  // namespace install_refusal

using InstallRefusal =
    std::variant<install_refusal::NoObservations, install_refusal::TooFewMarkers,
                 install_refusal::TooFewResiduals, install_refusal::MarkersCollinear,
                 install_refusal::SinglePose, install_refusal::NoiseNotPositive,
                 install_refusal::NotDetermined, install_refusal::MarkerBehindCamera,
                 install_refusal::MarkerAtViewEdge, install_refusal::DidNotConverge,
                 install_refusal::ResidualsTooLarge>;
// The verdict a refusal stands for.
InstallVerdict verdict_of(const InstallRefusal& refusal);

struct InstallCalibration {
  InstallVerdict verdict = InstallVerdict::accepted;
  std::optional<InstallRefusal> refusal;  // why it was refused; empty when accepted
  RobotGeometry geometry;                 // the believed geometry with the estimates in place
  std::array<double, kInstallParameterCount> standard_deviation{};  // 0 where held
  std::vector<MarkerResidual> markers;
  std::vector<double> residual_px;  // per observation, in input order
  double rms_px = 0.0;
  int iterations = 0;
  bool accepted() const { return verdict == InstallVerdict::accepted; }
};

// Starts from `believed` (only H, the offsets and the mount rotation are
// changed). Never throws on bad data: a set that cannot determine the
// unknowns yields a refusal with its reason.
InstallCalibration calibrate_installation(const std::vector<InstallObservation>& observations,
                                          const RobotGeometry& believed,
                                          const CameraIntrinsics& camera,
                                          const InstallOptions& options = {});

}  // namespace firetrack::geometry
