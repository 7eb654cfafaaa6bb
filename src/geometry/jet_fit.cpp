// The jet's drag and exit speed coefficient from observed landings
// (docs/algorithms.md, "the jet fit"), and a jet's range tabulated over
// joint 2.

#include "firetrack/geometry/jet_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace firetrack::geometry {
namespace {

// The fit's unknowns: the drag's logarithm (the drag is positive and acts
// by orders of magnitude) and the coefficient.
struct Unknowns {
  double log_drag = 0.0;
  double coefficient = 0.0;
};

constexpr double kDerivativeStep = 1e-4;
constexpr double kInitialDamping = 1e-3;
constexpr double kMaxDamping = 1e10;
// A step this small in ln(drag) and the coefficient changes no range by a
// millimetre: converged.
constexpr double kConverged = 1e-6;
constexpr double kTableStepS = 0.02;

Unknowns clamp_to(const Unknowns& unknowns, const JetFitBounds& bounds) {
  return {std::clamp(unknowns.log_drag, std::log(bounds.drag_min_per_m),
                     std::log(bounds.drag_max_per_m)),
          std::clamp(unknowns.coefficient, bounds.velocity_coefficient_min,
                     bounds.velocity_coefficient_max)};
}

// The ranges the candidate jet lands at, one per shot; empty where one
// does not land.
std::optional<Eigen::VectorXd> predicted_ranges(const RobotKinematics& kinematics,
                                                const JetParameters& configured,
                                                std::span<const JetShot> shots,
                                                const Unknowns& unknowns, double step_s) {
  JetParameters candidate = with_fit(configured, std::exp(unknowns.log_drag), unknowns.coefficient);
  candidate.step_s = step_s;
  const JetBallistics jet(kinematics, candidate);
  Eigen::VectorXd ranges(static_cast<Eigen::Index>(shots.size()));
  for (std::size_t i = 0; i < shots.size(); ++i) {
    const auto landing = jet.landing(shots[i].command);
    if (!landing) return std::nullopt;
    ranges(static_cast<Eigen::Index>(i)) = landing->range_m();
  }
  return ranges;
}

struct Evaluation {
  Eigen::VectorXd residuals;  // the shots' (observed minus predicted), then the two pulls
  double cost = std::numeric_limits<double>::infinity();
};

class Problem {
 public:
  Problem(const RobotKinematics& kinematics, const JetParameters& configured,
          std::span<const JetShot> shots, const Unknowns& prior, const JetFitOptions& options)
      : kinematics_(kinematics),
        configured_(configured),
        shots_(shots),
        prior_(prior),
        options_(options),
        observed_(static_cast<Eigen::Index>(shots.size())) {
    for (std::size_t i = 0; i < shots.size(); ++i) {
      observed_(static_cast<Eigen::Index>(i)) = shots[i].landing_m.norm();
    }
  }

  std::optional<Eigen::VectorXd> ranges(const Unknowns& unknowns) const {
    return predicted_ranges(kinematics_, configured_, shots_, unknowns, options_.step_s);
  }

  Evaluation evaluate(const Unknowns& unknowns) const {
    Evaluation evaluation;
    const auto predicted = ranges(unknowns);
    if (!predicted) return evaluation;
    const Eigen::Index n = observed_.size();
    evaluation.residuals.resize(n + 2);
    evaluation.residuals.head(n) = observed_ - *predicted;
    evaluation.residuals(n) = drag_weight() * (unknowns.log_drag - prior_.log_drag);
    evaluation.residuals(n + 1) =
        coefficient_weight() * (unknowns.coefficient - prior_.coefficient);
    evaluation.cost = evaluation.residuals.squaredNorm();
    return evaluation;
  }

  // d(residuals)/d(unknowns), the ranges by forward differences.
  std::optional<Eigen::MatrixXd> jacobian(const Unknowns& at, const Eigen::VectorXd& ranges) const {
    const Eigen::Index n = observed_.size();
    Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(n + 2, 2);
    const auto drag_moved = this->ranges({at.log_drag + kDerivativeStep, at.coefficient});
    const auto coefficient_moved = this->ranges({at.log_drag, at.coefficient + kDerivativeStep});
    if (!drag_moved || !coefficient_moved) return std::nullopt;
    jacobian.col(0).head(n) = -(*drag_moved - ranges) / kDerivativeStep;
    jacobian.col(1).head(n) = -(*coefficient_moved - ranges) / kDerivativeStep;
    jacobian(n, 0) = drag_weight();
    jacobian(n + 1, 1) = coefficient_weight();
    return jacobian;
  }

  Eigen::Index shot_count() const { return observed_.size(); }
  double drag_weight() const { return options_.prior_m / options_.drag_log_spread; }
  double coefficient_weight() const {
    return options_.prior_m / (options_.coefficient_spread * prior_.coefficient);
  }

 private:
  const RobotKinematics& kinematics_;
  const JetParameters& configured_;
  std::span<const JetShot> shots_;
  Unknowns prior_;
  const JetFitOptions& options_;
  Eigen::VectorXd observed_;
};

std::string check_inputs(const JetParameters& configured, std::span<const JetShot> shots,
                         const JetFitBounds& bounds, const JetFitOptions& options) {
  if (shots.empty()) return "no shots to fit";
  for (std::size_t i = 0; i < shots.size(); ++i) {
    const JetShot& shot = shots[i];
    if (!std::isfinite(shot.command.theta1_deg) || !std::isfinite(shot.command.theta2_deg) ||
        !shot.landing_m.allFinite()) {
      return "shot " + std::to_string(i + 1) + " has a value that is not finite";
    }
  }
  if (!(bounds.drag_min_per_m > 0.0) || !(bounds.drag_max_per_m >= bounds.drag_min_per_m) ||
      !std::isfinite(bounds.drag_max_per_m)) {
    return "the drag bounds must be positive, finite and in order";
  }
  if (!(bounds.velocity_coefficient_min > 0.0) ||
      !(bounds.velocity_coefficient_max >= bounds.velocity_coefficient_min) ||
      !std::isfinite(bounds.velocity_coefficient_max)) {
    return "the velocity coefficient bounds must be positive, finite and in order";
  }
  if (!(configured.drag_per_m > 0.0) || !(configured.nozzle_velocity_coefficient > 0.0)) {
    return "the configured jet needs a positive drag and velocity coefficient to start from";
  }
  if (!(options.prior_m >= 0.0) || !(options.drag_log_spread > 0.0) ||
      !(options.coefficient_spread > 0.0) || !(options.step_s > 0.0) ||
      options.max_iterations < 1) {
    return "the fit's options are invalid (a negative pull, spread, step or iterations)";
  }
  return {};
}

}  // namespace

JetParameters with_fit(const JetParameters& configured, double drag_per_m,
                       double nozzle_velocity_coefficient) {
  JetParameters jet = configured;
  jet.drag_per_m = drag_per_m;
  jet.nozzle_velocity_coefficient = nozzle_velocity_coefficient;
  return jet;
}

Expected<JetFit, std::string> fit_jet(const RobotKinematics& kinematics,
                                      const JetParameters& configured,
                                      std::span<const JetShot> shots, const JetFitBounds& bounds,
                                      const JetFitOptions& options) {
  if (std::string problem = check_inputs(configured, shots, bounds, options); !problem.empty()) {
    return unexpected(problem);
  }
  // Start from, and pull toward, the configured jet (within the bounds).
  const Unknowns prior =
      clamp_to({std::log(configured.drag_per_m), configured.nozzle_velocity_coefficient}, bounds);
  const Problem problem(kinematics, configured, shots, prior, options);
  Unknowns current = prior;
  if (options.start_drag_per_m && *options.start_drag_per_m > 0.0 &&
      options.start_velocity_coefficient) {
    current = clamp_to({std::log(*options.start_drag_per_m), *options.start_velocity_coefficient},
                       bounds);
  }
  Evaluation evaluation = problem.evaluate(current);
  if (!std::isfinite(evaluation.cost) &&
      (current.log_drag != prior.log_drag || current.coefficient != prior.coefficient)) {
    current = prior;
    evaluation = problem.evaluate(current);
  }
  if (!std::isfinite(evaluation.cost)) {
    return unexpected(std::string("the configured jet does not land at every shot's command"));
  }
  double damping = kInitialDamping;
  int iterations = 0;
  for (; iterations < options.max_iterations; ++iterations) {
    const auto ranges = problem.ranges(current);
    const auto jacobian = ranges ? problem.jacobian(current, *ranges) : std::nullopt;
    if (!jacobian) break;
    const Eigen::Matrix2d normal = jacobian->transpose() * *jacobian;
    const Eigen::Vector2d gradient = jacobian->transpose() * evaluation.residuals;
    bool improved = false;
    Eigen::Vector2d step = Eigen::Vector2d::Zero();
    while (damping < kMaxDamping) {
      Eigen::Matrix2d damped = normal;
      damped.diagonal() += damping * normal.diagonal().cwiseMax(1e-12);
      step = damped.ldlt().solve(-gradient);
      const Unknowns trial =
          clamp_to({current.log_drag + step(0), current.coefficient + step(1)}, bounds);
      const Evaluation trial_evaluation = problem.evaluate(trial);
      if (trial_evaluation.cost < evaluation.cost) {
        step = {trial.log_drag - current.log_drag, trial.coefficient - current.coefficient};
        current = trial;
        evaluation = trial_evaluation;
        damping = std::max(damping / 3.0, 1e-12);
        improved = true;
        break;
      }
      damping *= 4.0;
    }
    if (!improved || step.cwiseAbs().maxCoeff() < kConverged) break;
  }

  JetFit fit;
  fit.drag_per_m = std::exp(current.log_drag);
  fit.nozzle_velocity_coefficient = current.coefficient;
  const Eigen::Index n = problem.shot_count();
  fit.residuals_m.assign(evaluation.residuals.data(), evaluation.residuals.data() + n);
  fit.rms_residual_m =
      std::sqrt(evaluation.residuals.head(n).squaredNorm() / static_cast<double>(n));
  fit.iterations = iterations;
  const auto near = [](double value, double bound) {
    return std::abs(value - bound) <= 1e-9 * std::max(1.0, std::abs(bound));
  };
  fit.drag_at_bound =
      near(fit.drag_per_m, bounds.drag_min_per_m) || near(fit.drag_per_m, bounds.drag_max_per_m);
  fit.velocity_coefficient_at_bound =
      near(fit.nozzle_velocity_coefficient, bounds.velocity_coefficient_min) ||
      near(fit.nozzle_velocity_coefficient, bounds.velocity_coefficient_max);
  return fit;
}

JetRangeTable::JetRangeTable(const JetBallistics& jet, double joint2_min_deg, double joint2_max_deg,
                             double step_deg)
    : min_deg_(joint2_min_deg), step_deg_(step_deg > 0.0 ? step_deg : 0.5) {
  const double span_deg = std::max(joint2_max_deg - joint2_min_deg, 0.0);
  const auto samples = static_cast<std::size_t>(std::floor(span_deg / step_deg_ + 1e-9)) + 1;
  ranges_m_.resize(samples, std::numeric_limits<double>::quiet_NaN());
  // Flown with a coarser step than the controller's: the landing is
  // interpolated to the integrator's order, and a table is hundreds of them.
  JetParameters coarse = jet.parameters();
  coarse.step_s = std::max(coarse.step_s, kTableStepS);
  const JetBallistics fast(jet.kinematics(), coarse);
  for (std::size_t i = 0; i < samples; ++i) {
    const double theta2_deg = min_deg_ + step_deg_ * static_cast<double>(i);
    if (const auto landing = fast.landing({0.0, theta2_deg})) {
      ranges_m_[i] = landing->range_m();
      if (ranges_m_[i] > reach_m_) {
        reach_m_ = ranges_m_[i];
        reach_index_ = i;
      }
    }
  }
  reach_theta2_deg_ = min_deg_ + step_deg_ * static_cast<double>(reach_index_);
}

std::optional<double> JetRangeTable::theta2_for_range_deg(double range_m) const {
  if (!std::isfinite(range_m) || range_m > reach_m_) return std::nullopt;
  // The rising side, from the lowest command up to the reach.
  for (std::size_t i = 0; i < reach_index_; ++i) {
    const double low = ranges_m_[i];
    const double high = ranges_m_[i + 1];
    if (std::isnan(low) || std::isnan(high) || !(high > low)) continue;
    if (range_m >= low && range_m <= high) {
      const double fraction = (range_m - low) / (high - low);
      return min_deg_ + step_deg_ * (static_cast<double>(i) + fraction);
    }
  }
  if (reach_index_ == 0 && !ranges_m_.empty() && std::abs(range_m - ranges_m_[0]) < 1e-9) {
    return min_deg_;
  }
  return std::nullopt;
}

std::optional<double> JetRangeTable::range_at_m(double theta2_deg) const {
  if (!std::isfinite(theta2_deg) || ranges_m_.empty()) return std::nullopt;
  const double position = (theta2_deg - min_deg_) / step_deg_;
  if (position < 0.0 || position > static_cast<double>(ranges_m_.size() - 1)) return std::nullopt;
  const auto low = static_cast<std::size_t>(std::floor(position));
  const std::size_t high = std::min(low + 1, ranges_m_.size() - 1);
  const double fraction = position - static_cast<double>(low);
  const double value = ranges_m_[low] + fraction * (ranges_m_[high] - ranges_m_[low]);
  if (std::isnan(value)) return std::nullopt;
  return value;
}

}  // namespace firetrack::geometry
