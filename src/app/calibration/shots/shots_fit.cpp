// The compensation fit from test shots: checks each shot against the
// configuration, hands the samples to geometry::fit_compensation_slopes (the
// one least-squares fit of eq 9) and turns its residuals into metres.

#include "firetrack/app/calibration/shots_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "firetrack/app/calibration/compensation_messages.hpp"
#include "firetrack/geometry/angles.hpp"
#include "firetrack/geometry/compensation.hpp"
#include "firetrack/geometry/compensation_breakpoints.hpp"
#include "firetrack/geometry/jet_fit.hpp"

namespace firetrack::app::calibration {

namespace {

// config.cpp accepts slopes in this range (read_compensation).
constexpr double kMaxAbsSlope = 5.0;

std::string shot_name(const TestShot& shot, std::size_t index) {
  return "shot " + std::to_string(index + 1) + " (line " + std::to_string(shot.line) + ")";
}

std::string number_text(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6f", value);
  std::string text = buffer;
  // Trim trailing zeros but keep one decimal, so that TOML reads a float.
  while (text.size() > 1 && text.back() == '0' && text[text.size() - 2] != '.') text.pop_back();
  return text;
}

std::string list_text(const std::vector<double>& values) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) text += ", ";
    text += number_text(values[i]);
  }
  return text + "]";
}

std::string check_shot(const TestShot& shot, std::size_t index, const FiretrackConfig& config,
                       const ShotsFitOptions& options) {
  const std::string name = shot_name(shot, index);
  if (!std::isfinite(shot.theta1_deg) || !std::isfinite(shot.theta2_deg) ||
      !std::isfinite(shot.range_m) || (shot.landing_m && !shot.landing_m->allFinite())) {
    return name + ": a value is not finite";
  }
  const geometry::AimLimits& limits = config.limits;
  if (shot.theta2_deg < limits.joint2_min_deg || shot.theta2_deg > limits.joint2_max_deg) {
    std::ostringstream message;
    message << name << ": theta2_deg " << shot.theta2_deg << " is outside joint 2's limits ("
            << limits.joint2_min_deg << " to " << limits.joint2_max_deg << " deg), not reachable";
    return message.str();
  }
  if (shot.theta1_deg < limits.joint1_min_deg || shot.theta1_deg > limits.joint1_max_deg) {
    std::ostringstream message;
    message << name << ": theta1_deg " << shot.theta1_deg << " is outside joint 1's limits ("
            << limits.joint1_min_deg << " to " << limits.joint1_max_deg << " deg), not reachable";
    return message.str();
  }
  if (shot.landing_m && shot.range_m >= options.min_range_for_bearing_m) {
    const geometry::RobotKinematics kinematics(config.robot);
    const double azimuth_deg =
        kinematics.geometric_from_joint({shot.theta1_deg, shot.theta2_deg}).theta1_deg;
    const double bearing_deg =
        geometry::degrees_from_radians(std::atan2(shot.landing_m->y(), shot.landing_m->x()));
    const double off_deg = std::remainder(bearing_deg - azimuth_deg, 360.0);
    if (std::abs(off_deg) > options.max_bearing_error_deg) {
      std::ostringstream message;
      message << name << ": the landing point lies at bearing " << bearing_deg << " deg, "
              << off_deg << " deg from the commanded azimuth " << azimuth_deg << " deg (more than "
              << options.max_bearing_error_deg
              << "): not in front of the nozzle; wrong shot or wrong joint 1 zero?";
      return message.str();
    }
  }
  return {};
}

// The jet fitted to the shots' (command, landing) pairs; a shot with only a
// range lands on its command's azimuth, which is all the fit reads.
Expected<JetFitResult, std::string> fit_shot_jet(const std::vector<TestShot>& shots,
                                                 const FiretrackConfig& config) {
  const geometry::RobotKinematics kinematics(config.robot);
  std::vector<geometry::JetShot> pairs;
  for (const TestShot& shot : shots) {
    const geometry::JointAngles command{shot.theta1_deg, shot.theta2_deg};
    Eigen::Vector2d landing_m;
    if (shot.landing_m) {
      landing_m = *shot.landing_m;
    } else {
      const double azimuth_rad =
          geometry::radians_from_degrees(kinematics.geometric_from_joint(command).theta1_deg);
      landing_m = shot.range_m * Eigen::Vector2d(std::cos(azimuth_rad), std::sin(azimuth_rad));
    }
    pairs.push_back({command, landing_m});
  }
  const control::JetLearningConfig& learning = config.control.jet_learning;
  const auto fit =
      geometry::fit_jet(kinematics, config.jet, pairs,
                        {learning.drag_min_per_m, learning.drag_max_per_m,
                         learning.velocity_coefficient_min, learning.velocity_coefficient_max});
  if (!fit) return unexpected(fit.error());
  JetFitResult result;
  result.drag_per_m = fit->drag_per_m;
  result.nozzle_velocity_coefficient = fit->nozzle_velocity_coefficient;
  result.drag_at_bound = fit->drag_at_bound;
  result.velocity_coefficient_at_bound = fit->velocity_coefficient_at_bound;
  result.residuals_m = fit->residuals_m;
  result.rms_residual_m = fit->rms_residual_m;
  const geometry::JetBallistics fitted(
      kinematics,
      geometry::with_fit(config.jet, fit->drag_per_m, fit->nozzle_velocity_coefficient));
  result.reach_m =
      geometry::JetRangeTable(fitted, config.limits.joint2_min_deg, config.limits.joint2_max_deg)
          .reach_m();
  result.config_fragment =
      jet_fragment(config.jet, fit->drag_per_m, fit->nozzle_velocity_coefficient);
  return result;
}

}  // namespace

std::string jet_fragment(const geometry::JetParameters& configured, double drag_per_m,
                         double nozzle_velocity_coefficient) {
  std::string text = "[jet]\n";
  double pressure_mpa = configured.pressure_mpa;
  double coefficient = nozzle_velocity_coefficient;
  if (coefficient > 1.0) {
    // The same exit speed, v = Cv sqrt(2 p / rho), with a coefficient [jet] takes.
    text +=
        "# The fitted exit speed is above Bernoulli's at the configured pressure: the supply\n"
        "# gives more. The pressure is raised to match, with a coefficient of 1.\n";
    pressure_mpa *= coefficient * coefficient;
    coefficient = 1.0;
  }
  text += "pressure_mpa = " + number_text(pressure_mpa) + "\n";
  text += "nozzle_velocity_coefficient = " + number_text(coefficient) + "\n";
  text += "drag_per_m = " + number_text(drag_per_m) + "\n";
  return text;
}

std::string compensation_fragment(const std::vector<double>& breakpoints_deg,
                                  const std::vector<double>& slopes) {
  return "[compensation]\nbreakpoints_deg = " + list_text(breakpoints_deg) +
         "\nslopes = " + list_text(slopes) + "\n";
}

Expected<ShotsFitResult, std::string> fit_shots(const std::vector<TestShot>& shots,
                                                const FiretrackConfig& config,
                                                const ShotsFitOptions& options) {
  const std::vector<double> breakpoints_deg = options.breakpoints_deg.empty()
                                                  ? config.compensation_breakpoints_deg
                                                  : options.breakpoints_deg;
  if (breakpoints_deg.size() < 2) return unexpected(std::string("needs at least two breakpoints"));
  for (std::size_t i = 0; i < breakpoints_deg.size(); ++i) {
    if (!std::isfinite(breakpoints_deg[i]) ||
        (i > 0 && !(breakpoints_deg[i] > breakpoints_deg[i - 1]))) {
      return unexpected("breakpoints must be finite and increase strictly (breakpoint " +
                        std::to_string(i + 1) + ")");
    }
  }
  const std::size_t slope_count = breakpoints_deg.size() - 1;
  if (shots.size() < slope_count) {
    return unexpected("fewer shots (" + std::to_string(shots.size()) + ") than slopes to fit (" +
                      std::to_string(slope_count) + ")");
  }
  const double height_m = config.robot.height_m;
  const geometry::RobotKinematics kinematics(config.robot);
  std::vector<geometry::CompensationShot> samples;
  std::vector<double> line_of_sight_deg;
  for (std::size_t i = 0; i < shots.size(); ++i) {
    if (std::string problem = check_shot(shots[i], i, config, options); !problem.empty()) {
      return unexpected(problem);
    }
    const double command_deg =
        kinematics.geometric_from_joint({shots[i].theta1_deg, shots[i].theta2_deg}).theta2_deg;
    samples.push_back({command_deg, shots[i].range_m});
    // Eq 8 from the pivot height, as the aim solver sees the fire.
    line_of_sight_deg.push_back(
        geometry::degrees_from_radians(std::atan(shots[i].range_m / height_m)));
  }
  // A slope is a slope only where shots fall inside its segment (shots
  // beyond it alone would fix it through an offset, which is not a fit),
  // and two at least, so that one bad shot shows instead of setting it.
  const double max_extrapolation_deg = config.control.test_shots.max_extrapolation_deg;
  const ShotsCoverage start_coverage =
      shots_coverage(breakpoints_deg, line_of_sight_deg, height_m,
                     config.limits.monitoring_radius_m, max_extrapolation_deg);
  if (std::string problem = thin_segment_problem(start_coverage); !problem.empty()) {
    const auto [low, high] =
        std::minmax_element(line_of_sight_deg.begin(), line_of_sight_deg.end());
    std::ostringstream span;
    span << problem << " (the shots' lines of sight span " << *low << " to " << *high << " deg)";
    return unexpected(span.str());
  }
  std::vector<std::string> warnings;
  if (std::string problem = extrapolation_problem(start_coverage); !problem.empty()) {
    if (!options.allow_extrapolation) return unexpected(problem);
    warnings.push_back(problem + " (let through by --allow-extrapolation)");
  }

  const auto moved = geometry::fit_compensation_breakpoints(
      samples, height_m, breakpoints_deg, {.free_indices = options.free_breakpoints});
  if (!moved) return unexpected(describe(moved.error()));
  const std::vector<double>& fitted_breakpoints_deg = moved->breakpoints_deg;
  const geometry::CompensationFit& fit = moved->fit;
  for (std::size_t i = 0; i < fit.slopes.size(); ++i) {
    if (fit.slopes[i] < 0.0) {
      return unexpected("fitted slope k" + std::to_string(i + 1) + " = " +
                        number_text(fit.slopes[i]) +
                        " is negative: the compensation would shrink as the fire gets farther, "
                        "which a real jet's does not; usually too few or a bad shot in segment " +
                        std::to_string(i + 1) +
                        ": check its shots' residuals, add shots there or drop a breakpoint");
    }
    if (std::abs(fit.slopes[i]) > kMaxAbsSlope) {
      return unexpected("fitted slope k" + std::to_string(i + 1) + " = " +
                        number_text(fit.slopes[i]) +
                        " lies outside the -5 to 5 the configuration accepts; check the shots");
    }
  }
  const auto compensation =
      geometry::ElevationCompensation::create(fitted_breakpoints_deg, fit.slopes);
  if (!compensation) return unexpected(describe(compensation.error()));

  ShotsFitResult result;
  result.breakpoints_deg = fitted_breakpoints_deg;
  result.start_breakpoints_deg = breakpoints_deg;
  if (!options.free_breakpoints.empty()) {
    result.start_rms_residual_deg = moved->start_rms_residual_deg;
  }
  result.slopes = fit.slopes;
  double sum_squares_m = 0.0;
  for (std::size_t i = 0; i < shots.size(); ++i) {
    ShotResidual residual;
    residual.line = shots[i].line;
    residual.command_theta2_deg = samples[i].command_theta2_deg;
    residual.line_of_sight_deg = line_of_sight_deg[i];
    residual.observed_compensation_deg = samples[i].command_theta2_deg - line_of_sight_deg[i];
    residual.fitted_compensation_deg = compensation->compensation_deg(line_of_sight_deg[i]);
    residual.residual_deg = fit.residuals_deg[i];
    const int segment = segment_of(fitted_breakpoints_deg, line_of_sight_deg[i]);
    const double local_slope = segment < 0 ? 0.0 : fit.slopes[static_cast<std::size_t>(segment)];
    const double cosine = std::cos(geometry::radians_from_degrees(line_of_sight_deg[i]));
    // A command changed by d moves the line of sight by d / (1 + k); where
    // the fitted command does not rise with the line of sight there is no
    // first-order answer, and the metres are left at the steepest figure.
    const double gain = std::max(1.0 + local_slope, 0.05);
    residual.residual_m =
        geometry::radians_from_degrees(residual.residual_deg) / gain * height_m / (cosine * cosine);
    sum_squares_m += residual.residual_m * residual.residual_m;
    result.max_abs_residual_m = std::max(result.max_abs_residual_m, std::abs(residual.residual_m));
    result.shots.push_back(residual);
  }
  result.rms_residual_deg = fit.rms_residual_deg;
  result.rms_residual_m = std::sqrt(sum_squares_m / static_cast<double>(shots.size()));
  result.config_fragment = compensation_fragment(result.breakpoints_deg, result.slopes);
  result.coverage = shots_coverage(fitted_breakpoints_deg, line_of_sight_deg, height_m,
                                   config.limits.monitoring_radius_m, max_extrapolation_deg);
  add_residuals(result.coverage, result.shots);
  result.warnings = std::move(warnings);
  if (auto jet = fit_shot_jet(shots, config)) {
    result.jet = std::move(*jet);
  } else {
    result.jet_refusal = jet.error();
  }
  return result;
}

}  // namespace firetrack::app::calibration
