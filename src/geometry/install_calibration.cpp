#include "firetrack/geometry/install_calibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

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
std::optional<install_refusal::NotDetermined> undetermined(const Eigen::MatrixXd& covariance,
                                                           const std::vector<int>& free,
                                                           const InstallOptions& options) {
  for (Eigen::Index a = 0; a < covariance.rows(); ++a) {
    const double sd = std::sqrt(covariance(a, a));
    const int parameter = free[static_cast<std::size_t>(a)];
    if (sd <= tolerance_of(parameter, options)) continue;
    install_refusal::NotDetermined refusal;
    refusal.parameter = static_cast<InstallParameter>(parameter);
    refusal.pixel_noise_px = options.pixel_noise_px;
    refusal.standard_deviation = sd > 1e6 ? std::numeric_limits<double>::infinity() : sd;
    refusal.limit = tolerance_of(parameter, options);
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
      refusal.trades_off_with =
          static_cast<InstallParameter>(free[static_cast<std::size_t>(partner)]);
      refusal.correlation = strongest;
    }
    return refusal;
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

InstallCalibration refused(InstallCalibration result, InstallRefusal refusal) {
  result.verdict = verdict_of(refusal);
  result.refusal = std::move(refusal);
  return result;
}

// Refusals that follow from the set's layout alone, before any fitting.
std::optional<InstallRefusal> layout_problem(const std::vector<InstallObservation>& observations,
                                             int free_count) {
  std::map<std::string, Eigen::Vector2d> markers;
  for (const InstallObservation& o : observations) markers.try_emplace(o.marker, o.ground_m);
  if (markers.size() < 3) {
    return install_refusal::TooFewMarkers{static_cast<int>(markers.size())};
  }
  if (2 * static_cast<int>(observations.size()) < free_count) {
    return install_refusal::TooFewResiduals{static_cast<int>(observations.size()), free_count};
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
    return install_refusal::MarkersCollinear{static_cast<int>(markers.size()), across_m};
  }
  const JointAngles& first = observations.front().joints;
  const bool one_pose = std::all_of(observations.begin(), observations.end(), [&](const auto& o) {
    return std::abs(o.joints.theta1_deg - first.theta1_deg) < 1e-6 &&
           std::abs(o.joints.theta2_deg - first.theta2_deg) < 1e-6;
  });
  if (one_pose) return install_refusal::SinglePose{};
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

InstallVerdict verdict_of(const InstallRefusal& refusal) {
  using namespace install_refusal;
  struct Verdict {
    InstallVerdict operator()(const NoObservations&) const {
      return InstallVerdict::too_few_observations;
    }
    InstallVerdict operator()(const TooFewMarkers&) const {
      return InstallVerdict::too_few_observations;
    }
    InstallVerdict operator()(const TooFewResiduals&) const {
      return InstallVerdict::too_few_observations;
    }
    InstallVerdict operator()(const MarkersCollinear&) const {
      return InstallVerdict::markers_collinear;
    }
    InstallVerdict operator()(const SinglePose&) const { return InstallVerdict::single_pose; }
    InstallVerdict operator()(const NoiseNotPositive&) const {
      return InstallVerdict::not_determined;
    }
    InstallVerdict operator()(const NotDetermined&) const { return InstallVerdict::not_determined; }
    InstallVerdict operator()(const MarkerBehindCamera&) const {
      return InstallVerdict::marker_not_visible;
    }
    InstallVerdict operator()(const MarkerAtViewEdge&) const {
      return InstallVerdict::marker_not_visible;
    }
    InstallVerdict operator()(const DidNotConverge&) const {
      return InstallVerdict::did_not_converge;
    }
    InstallVerdict operator()(const ResidualsTooLarge&) const {
      return InstallVerdict::residuals_too_large;
    }
  };
  return std::visit(Verdict{}, refusal);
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
    return refused(result, install_refusal::NoObservations{});
  }
  // With no pixel noise assumed every standard deviation is zero, and a set
  // that cannot determine the unknowns would pass as if it did.
  if (!(options.pixel_noise_px > 0.0) || !(options.max_rms_px > 0.0)) {
    return refused(result,
                   install_refusal::NoiseNotPositive{options.pixel_noise_px, options.max_rms_px});
  }
  if (const auto problem_found = layout_problem(observations, problem.free_count())) {
    return refused(result, *problem_found);
  }

  ParameterVector p = parameters_of(believed);
  int behind = -1;
  auto r = problem.residuals(p, &behind);
  if (!r) {
    const auto& o = observations[static_cast<std::size_t>(behind)];
    return refused(result, install_refusal::MarkerBehindCamera{o.marker, o.joints});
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
    if (!j) return refused(result, install_refusal::MarkerAtViewEdge{});
    if (auto why =
            undetermined(covariance_of(*j, options.pixel_noise_px), problem.free(), options)) {
      return refused(result, *why);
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
    return refused(result, install_refusal::DidNotConverge{options.max_iterations});
  }
  if (result.rms_px > options.max_rms_px) {
    install_refusal::ResidualsTooLarge refusal{result.rms_px, options.max_rms_px, {}, {}};
    refusal.worst = result.markers;
    std::sort(refusal.worst.begin(), refusal.worst.end(),
              [](const auto& a, const auto& b) { return a.rms_px > b.rms_px; });
    const auto over = std::find_if(
        refusal.worst.empty() ? refusal.worst.end() : refusal.worst.begin() + 1,
        refusal.worst.end(), [&](const auto& m) { return m.rms_px <= options.max_rms_px; });
    refusal.worst.erase(over, refusal.worst.end());
    if (look_for_suspects) {
      refusal.suspects = suspects(observations, result.markers, believed, camera, options);
    }
    return refused(result, std::move(refusal));
  }
  return result;
}

}  // namespace

}  // namespace firetrack::geometry
