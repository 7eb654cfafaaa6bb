#include "firetrack/geometry/install_calibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "firetrack/geometry/localisation.hpp"

namespace firetrack::geometry {

namespace {

using ParameterVector = Eigen::Matrix<double, kInstallParameterCount, 1>;

// Markers closer than this to a common line leave the rotation about that
// line (and H against range) to the joint poses alone: refused.
constexpr double kMinMarkerSpreadM = 0.5;
constexpr double kMinMarkerSpreadRatio = 0.02;
// Central differences: steps small against the estimates' tolerances and
// large against rounding (metres for H, degrees for the angles).
constexpr double kJacobianStep = 1e-4;

ParameterVector parameters_of(const RobotGeometry& geometry) {
  ParameterVector p;
  p << geometry.height_m, geometry.joint1_zero_offset_deg, geometry.joint2_zero_offset_deg,
      geometry.camera_mount.roll_deg, geometry.camera_mount.pitch_deg,
      geometry.camera_mount.yaw_deg;
  return p;
}

RobotGeometry geometry_with(RobotGeometry geometry, const ParameterVector& p) {
  geometry.height_m = p[0];
  geometry.joint1_zero_offset_deg = p[1];
  geometry.joint2_zero_offset_deg = p[2];
  geometry.camera_mount.roll_deg = p[3];
  geometry.camera_mount.pitch_deg = p[4];
  geometry.camera_mount.yaw_deg = p[5];
  return geometry;
}

class Problem {
 public:
  Problem(const std::vector<InstallObservation>& observations, const RobotGeometry& believed,
          const CameraIntrinsics& camera, const InstallOptions& options)
      : observations_(observations), believed_(believed), camera_(camera) {
    for (int i = 0; i < kInstallParameterCount; ++i) {
      if (!options.held[static_cast<std::size_t>(i)]) free_.push_back(i);
    }
  }

  int free_count() const { return static_cast<int>(free_.size()); }
  const std::vector<int>& free() const { return free_; }

  // Reprojection residuals (observed - predicted), two per observation; on
  // failure the index of the first observation behind the camera.
  std::optional<Eigen::VectorXd> residuals(const ParameterVector& p, int* behind = nullptr) const {
    const GroundLocaliser localiser(RobotKinematics(geometry_with(believed_, p)),
                                    CameraModel(camera_));
    Eigen::VectorXd r(2 * static_cast<Eigen::Index>(observations_.size()));
    for (std::size_t i = 0; i < observations_.size(); ++i) {
      const InstallObservation& o = observations_[i];
      const auto projection = localiser.project({o.ground_m.x(), o.ground_m.y(), 0.0}, o.joints);
      if (!projection) {
        if (behind) *behind = static_cast<int>(i);
        return std::nullopt;
      }
      r.segment<2>(2 * static_cast<Eigen::Index>(i)) = o.pixel_px - projection->pixel_px;
    }
    return r;
  }

  // d(predicted)/d(free parameters) = -d(residual)/dp.
  std::optional<Eigen::MatrixXd> jacobian(const ParameterVector& p) const {
    Eigen::MatrixXd j(2 * static_cast<Eigen::Index>(observations_.size()), free_count());
    for (int c = 0; c < free_count(); ++c) {
      ParameterVector plus = p;
      ParameterVector minus = p;
      plus[free_[static_cast<std::size_t>(c)]] += kJacobianStep;
      minus[free_[static_cast<std::size_t>(c)]] -= kJacobianStep;
      const auto r_plus = residuals(plus);
      const auto r_minus = residuals(minus);
      if (!r_plus || !r_minus) return std::nullopt;
      j.col(c) = (*r_minus - *r_plus) / (2.0 * kJacobianStep);
    }
    return j;
  }

  ParameterVector stepped(const ParameterVector& p, const Eigen::VectorXd& step) const {
    ParameterVector next = p;
    for (int c = 0; c < free_count(); ++c) next[free_[static_cast<std::size_t>(c)]] += step[c];
    return next;
  }

 private:
  const std::vector<InstallObservation>& observations_;
  RobotGeometry believed_;
  CameraIntrinsics camera_;
  std::vector<int> free_;
};

double tolerance_of(int parameter, const InstallOptions& options) {
  return parameter == 0 ? options.max_height_sd_m : options.max_angle_sd_deg;
}

std::string unit_of(int parameter) { return parameter == 0 ? " m" : " deg"; }

std::string number_text(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

// Covariance of the free parameters under the assumed pixel noise; a
// singular direction gets an infinite variance.
Eigen::MatrixXd covariance_of(const Eigen::MatrixXd& jacobian, double pixel_noise_px) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian, Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  Eigen::VectorXd inverse_square(s.size());
  const double floor = s.size() > 0 ? s[0] * 1e-12 : 0.0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    inverse_square[i] = s[i] > floor ? 1.0 / (s[i] * s[i]) : 1e300;
  }
  return pixel_noise_px * pixel_noise_px * svd.matrixV() * inverse_square.asDiagonal() *
         svd.matrixV().transpose();
}

// The first free parameter the set cannot pin down, with the one it is
// most entangled with, or nullopt where all are determined.
std::optional<std::string> undetermined(const Eigen::MatrixXd& covariance,
                                        const std::vector<int>& free,
                                        const InstallOptions& options) {
  for (Eigen::Index a = 0; a < covariance.rows(); ++a) {
    const double sd = std::sqrt(covariance(a, a));
    const int parameter = free[static_cast<std::size_t>(a)];
    if (sd <= tolerance_of(parameter, options)) continue;
    std::string text =
        std::string(install_parameter_name(static_cast<InstallParameter>(parameter))) +
        " cannot be determined from these observations: its standard deviation "
        "at " +
        number_text(options.pixel_noise_px) + " px noise would be " +
        (sd > 1e6 ? std::string("unbounded") : number_text(sd) + unit_of(parameter)) + " (limit " +
        number_text(tolerance_of(parameter, options)) + unit_of(parameter) + ")";
    Eigen::Index partner = -1;
    double strongest = 0.0;
    for (Eigen::Index b = 0; b < covariance.rows(); ++b) {
      if (b == a) continue;
      const double correlation =
          std::abs(covariance(a, b)) / std::sqrt(covariance(a, a) * covariance(b, b));
      if (correlation > strongest) {
        strongest = correlation;
        partner = b;
      }
    }
    if (partner >= 0 && strongest > 0.9) {
      text += "; it trades off against " +
              std::string(install_parameter_name(
                  static_cast<InstallParameter>(free[static_cast<std::size_t>(partner)]))) +
              " (correlation " + number_text(strongest) + ")";
    }
    text +=
        ". Add markers at other ranges and azimuths and sightings at other joint angles, "
        "or hold one of them at its believed value";
    return text;
  }
  return std::nullopt;
}

std::vector<MarkerResidual> marker_residuals(const std::vector<InstallObservation>& observations,
                                             const Eigen::VectorXd& r,
                                             std::vector<double>& per_observation) {
  std::vector<MarkerResidual> markers;
  std::map<std::string, std::size_t> index;
  std::vector<double> sum_square;
  per_observation.clear();
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const double length = r.segment<2>(2 * static_cast<Eigen::Index>(i)).norm();
    per_observation.push_back(length);
    auto [it, inserted] = index.try_emplace(observations[i].marker, markers.size());
    if (inserted) {
      markers.push_back({observations[i].marker, observations[i].ground_m, 0, 0.0, 0.0});
      sum_square.push_back(0.0);
    }
    MarkerResidual& marker = markers[it->second];
    ++marker.observations;
    marker.max_px = std::max(marker.max_px, length);
    sum_square[it->second] += length * length;
  }
  for (std::size_t m = 0; m < markers.size(); ++m) {
    markers[m].rms_px = std::sqrt(sum_square[m] / markers[m].observations);
  }
  return markers;
}

double rms_of(const Eigen::VectorXd& r) {
  return r.size() == 0 ? 0.0 : std::sqrt(r.squaredNorm() / (static_cast<double>(r.size()) / 2.0));
}

InstallCalibration refused(InstallCalibration result, InstallVerdict verdict, std::string reason) {
  result.verdict = verdict;
  result.reason = std::move(reason);
  return result;
}

// Refusals that follow from the set's layout alone, before any fitting.
std::optional<std::pair<InstallVerdict, std::string>> layout_problem(
    const std::vector<InstallObservation>& observations, int free_count) {
  std::map<std::string, Eigen::Vector2d> markers;
  for (const InstallObservation& o : observations) markers.try_emplace(o.marker, o.ground_m);
  if (markers.size() < 3) {
    return std::pair{InstallVerdict::too_few_observations,
                     "only " + std::to_string(markers.size()) +
                         " distinct marker(s): at least 3, not all on one line, are needed"};
  }
  if (2 * static_cast<int>(observations.size()) < free_count) {
    return std::pair{InstallVerdict::too_few_observations,
                     std::to_string(observations.size()) + " observations give " +
                         std::to_string(2 * observations.size()) + " residuals for " +
                         std::to_string(free_count) + " unknowns"};
  }
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& [name, point] : markers) mean += point;
  mean /= static_cast<double>(markers.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& [name, point] : markers) scatter += (point - mean) * (point - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter /
                                                             static_cast<double>(markers.size()));
  const double across_m = std::sqrt(std::max(0.0, eigen.eigenvalues()[0]));
  const double along_m = std::sqrt(std::max(0.0, eigen.eigenvalues()[1]));
  if (across_m < kMinMarkerSpreadM || across_m < kMinMarkerSpreadRatio * along_m) {
    return std::pair{InstallVerdict::markers_collinear,
                     "the " + std::to_string(markers.size()) +
                         " markers lie on one line (spread across it " + number_text(across_m) +
                         " m): the rotation about that line cannot be determined; survey "
                         "markers off the line"};
  }
  const JointAngles& first = observations.front().joints;
  const bool one_pose = std::all_of(observations.begin(), observations.end(), [&](const auto& o) {
    return std::abs(o.joints.theta1_deg - first.theta1_deg) < 1e-6 &&
           std::abs(o.joints.theta2_deg - first.theta2_deg) < 1e-6;
  });
  if (one_pose) {
    return std::pair{InstallVerdict::single_pose,
                     "every observation was taken at one pair of joint angles: the joints' zero "
                     "offsets cannot be told from the camera's mounting rotation; sight the "
                     "markers at several theta1 and theta2"};
  }
  return std::nullopt;
}

}  // namespace

const char* install_parameter_name(InstallParameter parameter) {
  switch (parameter) {
    case InstallParameter::height:
      return "height_m";
    case InstallParameter::joint1_zero_offset:
      return "joint1_zero_offset_deg";
    case InstallParameter::joint2_zero_offset:
      return "joint2_zero_offset_deg";
    case InstallParameter::mount_roll:
      return "mount_roll_deg";
    case InstallParameter::mount_pitch:
      return "mount_pitch_deg";
    case InstallParameter::mount_yaw:
      return "mount_yaw_deg";
  }
  return "?";
}

const char* install_verdict_name(InstallVerdict verdict) {
  switch (verdict) {
    case InstallVerdict::accepted:
      return "accepted";
    case InstallVerdict::too_few_observations:
      return "too_few_observations";
    case InstallVerdict::markers_collinear:
      return "markers_collinear";
    case InstallVerdict::single_pose:
      return "single_pose";
    case InstallVerdict::not_determined:
      return "not_determined";
    case InstallVerdict::marker_not_visible:
      return "marker_not_visible";
    case InstallVerdict::residuals_too_large:
      return "residuals_too_large";
    case InstallVerdict::did_not_converge:
      return "did_not_converge";
  }
  return "?";
}

namespace {

InstallCalibration fit(const std::vector<InstallObservation>& observations,
                       const RobotGeometry& believed, const CameraIntrinsics& camera,
                       const InstallOptions& options, bool look_for_suspects);

// The markers without which the rest fit: least squares spreads one bad
// marker's error over all of them, so the plain ranking can mislead.
std::vector<std::string> suspects(const std::vector<InstallObservation>& observations,
                                  const std::vector<MarkerResidual>& markers,
                                  const RobotGeometry& believed, const CameraIntrinsics& camera,
                                  const InstallOptions& options) {
  std::vector<std::string> found;
  for (const MarkerResidual& marker : markers) {
    std::vector<InstallObservation> others;
    for (const InstallObservation& o : observations) {
      if (o.marker != marker.marker) others.push_back(o);
    }
    const InstallCalibration without = fit(others, believed, camera, options, false);
    if (without.accepted()) found.push_back(marker.marker);
  }
  return found;
}

}  // namespace

InstallCalibration calibrate_installation(const std::vector<InstallObservation>& observations,
                                          const RobotGeometry& believed,
                                          const CameraIntrinsics& camera,
                                          const InstallOptions& options) {
  return fit(observations, believed, camera, options, true);
}

namespace {

InstallCalibration fit(const std::vector<InstallObservation>& observations,
                       const RobotGeometry& believed, const CameraIntrinsics& camera,
                       const InstallOptions& options, bool look_for_suspects) {
  InstallCalibration result;
  result.geometry = believed;
  const Problem problem(observations, believed, camera, options);
  if (observations.empty()) {
    return refused(result, InstallVerdict::too_few_observations, "no observations");
  }
  // With no pixel noise assumed every standard deviation is zero, and a set
  // that cannot determine the unknowns would pass as if it did.
  if (!(options.pixel_noise_px > 0.0) || !(options.max_rms_px > 0.0)) {
    return refused(result, InstallVerdict::not_determined,
                   "the assumed pixel noise (" + number_text(options.pixel_noise_px) +
                       " px) and the RMS limit (" + number_text(options.max_rms_px) +
                       " px) must be positive");
  }
  if (const auto problem_found = layout_problem(observations, problem.free_count())) {
    return refused(result, problem_found->first, problem_found->second);
  }

  ParameterVector p = parameters_of(believed);
  int behind = -1;
  auto r = problem.residuals(p, &behind);
  if (!r) {
    const auto& o = observations[static_cast<std::size_t>(behind)];
    return refused(result, InstallVerdict::marker_not_visible,
                   "marker " + o.marker + " lies behind the camera at theta1 " +
                       number_text(o.joints.theta1_deg) + " deg, theta2 " +
                       number_text(o.joints.theta2_deg) +
                       " deg with the believed geometry: check its coordinates and joint angles");
  }
  if (problem.free_count() == 0) {
    result.markers = marker_residuals(observations, *r, result.residual_px);
    result.rms_px = rms_of(*r);
    return result;
  }

  // Whether the set can pin the unknowns down depends on its layout, hardly
  // on the parameters' exact values: judged at the start, so that a bad set
  // is refused with the reason instead of a wandering fit.
  {
    const auto j = problem.jacobian(p);
    if (!j)
      return refused(result, InstallVerdict::marker_not_visible,
                     "a marker lies at the edge of the camera's view: check the sightings");
    if (auto why =
            undetermined(covariance_of(*j, options.pixel_noise_px), problem.free(), options)) {
      return refused(result, InstallVerdict::not_determined, *why);
    }
  }

  // Levenberg-Marquardt with Marquardt's diagonal scaling.
  double cost = r->squaredNorm();
  double lambda = 1e-3;
  bool converged = false;
  int iteration = 0;
  for (; iteration < options.max_iterations && !converged; ++iteration) {
    const auto j = problem.jacobian(p);
    if (!j) break;
    const Eigen::MatrixXd normal = j->transpose() * *j;
    const Eigen::VectorXd gradient = j->transpose() * *r;
    bool improved = false;
    while (lambda < 1e12) {
      Eigen::MatrixXd damped = normal;
      damped.diagonal() += lambda * normal.diagonal().cwiseMax(1e-12);
      const Eigen::VectorXd step = damped.ldlt().solve(gradient);
      const ParameterVector candidate = problem.stepped(p, step);
      const auto r_candidate = problem.residuals(candidate);
      if (r_candidate && r_candidate->squaredNorm() < cost) {
        const double previous = cost;
        p = candidate;
        r = r_candidate;
        cost = r->squaredNorm();
        lambda = std::max(lambda / 10.0, 1e-12);
        improved = true;
        converged = step.norm() < 1e-9 || previous - cost < 1e-14 * (1.0 + previous);
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) converged = true;  // no step lowers the cost: at the minimum
  }
  result.iterations = iteration;
  result.geometry = geometry_with(believed, p);
  result.markers = marker_residuals(observations, *r, result.residual_px);
  result.rms_px = rms_of(*r);
  if (const auto j = problem.jacobian(p)) {
    const Eigen::MatrixXd covariance = covariance_of(*j, options.pixel_noise_px);
    for (int c = 0; c < problem.free_count(); ++c) {
      result.standard_deviation[static_cast<std::size_t>(
          problem.free()[static_cast<std::size_t>(c)])] = std::sqrt(covariance(c, c));
    }
  }
  if (!converged) {
    return refused(result, InstallVerdict::did_not_converge,
                   "the fit did not settle in " + std::to_string(options.max_iterations) +
                       " iterations: check the believed geometry and the sightings");
  }
  if (result.rms_px > options.max_rms_px) {
    std::vector<MarkerResidual> worst = result.markers;
    std::sort(worst.begin(), worst.end(),
              [](const auto& a, const auto& b) { return a.rms_px > b.rms_px; });
    std::string list;
    for (const MarkerResidual& marker : worst) {
      if (marker.rms_px <= options.max_rms_px && !list.empty()) break;
      list += (list.empty() ? "" : ", ") + marker.marker + " " + number_text(marker.rms_px) + " px";
    }
    std::string suspect_text;
    if (look_for_suspects) {
      const auto names = suspects(observations, result.markers, believed, camera, options);
      for (const std::string& name : names)
        suspect_text += (suspect_text.empty() ? "" : ", ") + name;
      if (!names.empty()) {
        suspect_text = "; without marker " + suspect_text + " the rest fit within " +
                       number_text(options.max_rms_px) + " px RMS: suspect " +
                       (names.size() == 1 ? "it" : "one of them");
      }
    }
    if (suspect_text.empty()) suspect_text = "; worst markers: " + list;
    return refused(result, InstallVerdict::residuals_too_large,
                   "RMS residual " + number_text(result.rms_px) + " px exceeds " +
                       number_text(options.max_rms_px) + " px" + suspect_text +
                       " (check the survey, the identification in the image and the joint "
                       "angles recorded)");
  }
  return result;
}

}  // namespace

}  // namespace firetrack::geometry
