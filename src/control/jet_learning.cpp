#include "firetrack/control/jet_learning.hpp"

#include <algorithm>
#include <cmath>

namespace firetrack::control {
namespace {

// A landing may lie this far beyond what the bounds' weakest and strongest
// jets allow and still be taken: the localisation's own scatter, m.
constexpr double kPlausibleSlackM = 1.0;

geometry::JetFitBounds bounds_of(const JetLearningConfig& config) {
  return {config.drag_min_per_m, config.drag_max_per_m, config.velocity_coefficient_min,
          config.velocity_coefficient_max};
}

std::unique_ptr<geometry::JetBallistics> jet_with(const geometry::JetBallistics& model,
                                                  double drag_per_m, double coefficient) {
  return std::make_unique<geometry::JetBallistics>(
      model.kinematics(), geometry::with_fit(model.parameters(), drag_per_m, coefficient));
}

template <typename T>
std::unique_ptr<T> copy_of(const std::unique_ptr<T>& pointer) {
  return pointer ? std::make_unique<T>(*pointer) : nullptr;
}

}  // namespace

JetLearning::JetLearning(const JetLearningConfig& config, const geometry::JetBallistics& model,
                         const geometry::AimLimits& limits)
    : config_(config),
      model_(&model),
      limits_(limits),
      model_table_(std::make_shared<geometry::JetRangeTable>(model, limits.joint2_min_deg,
                                                             limits.joint2_max_deg)),
      weakest_(jet_with(model, config.drag_max_per_m, config.velocity_coefficient_min)),
      strongest_(jet_with(model, config.drag_min_per_m, config.velocity_coefficient_max)) {}

JetLearning::JetLearning(const JetLearning& other)
    : config_(other.config_),
      model_(other.model_),
      limits_(other.limits_),
      model_table_(other.model_table_),
      shots_(other.shots_),
      fit_(other.fit_),
      fitted_jet_(copy_of(other.fitted_jet_)),
      fitted_table_(copy_of(other.fitted_table_)),
      weakest_(copy_of(other.weakest_)),
      strongest_(copy_of(other.strongest_)),
      revision_(other.revision_) {}

JetLearning& JetLearning::operator=(const JetLearning& other) {
  if (this == &other) return *this;
  config_ = other.config_;
  model_ = other.model_;
  limits_ = other.limits_;
  model_table_ = other.model_table_;
  shots_ = other.shots_;
  fit_ = other.fit_;
  fitted_jet_ = copy_of(other.fitted_jet_);
  fitted_table_ = copy_of(other.fitted_table_);
  weakest_ = copy_of(other.weakest_);
  strongest_ = copy_of(other.strongest_);
  revision_ = other.revision_;
  return *this;
}

JetLearning::~JetLearning() = default;

const geometry::JetBallistics& JetLearning::jet() const {
  return fitted_jet_ ? *fitted_jet_ : *model_;
}

const geometry::JetRangeTable& JetLearning::range_table() const {
  return fitted_table_ ? *fitted_table_ : *model_table_;
}

bool JetLearning::learn(const geometry::JointAngles& command, const Eigen::Vector2d& landing_m) {
  if (!config_.enabled || !landing_m.allFinite() || !std::isfinite(command.theta1_deg) ||
      !std::isfinite(command.theta2_deg)) {
    return false;
  }
  // Only water some jet within the bounds could have thrown there.
  const auto weakest = weakest_->landing(command);
  const auto strongest = strongest_->landing(command);
  if (!weakest || !strongest) return false;
  const double range_m = landing_m.norm();
  if (range_m < weakest->range_m() - kPlausibleSlackM ||
      range_m > strongest->range_m() + kPlausibleSlackM) {
    return false;
  }
  shots_.push_back({command, landing_m});
  const auto keep = static_cast<std::size_t>(config_.max_shots);
  if (shots_.size() > keep) {
    shots_.erase(shots_.begin(),
                 shots_.begin() + static_cast<std::ptrdiff_t>(shots_.size() - keep));
  }
  ++revision_;
  const std::optional<geometry::JetFit> before = fit_;
  refit();
  if (!fit_) return before.has_value();
  return !before || before->drag_per_m != fit_->drag_per_m ||
         before->nozzle_velocity_coefficient != fit_->nozzle_velocity_coefficient;
}

void JetLearning::refit() {
  if (!config_.enabled || static_cast<int>(shots_.size()) < config_.min_shots || shots_.empty()) {
    fit_.reset();
    fitted_jet_.reset();
    fitted_table_.reset();
    return;
  }
  // From the previous fit where there is one: one more pair moves it little.
  geometry::JetFitOptions options;
  if (fit_) {
    options.start_drag_per_m = fit_->drag_per_m;
    options.start_velocity_coefficient = fit_->nozzle_velocity_coefficient;
  }
  auto fit = geometry::fit_jet(model_->kinematics(), model_->parameters(), shots_,
                               bounds_of(config_), options);
  if (!fit) {
    // Kept as before: the pairs stay, and the next one may fit.
    return;
  }
  fit_ = *fit;
  fitted_jet_ = jet_with(*model_, fit_->drag_per_m, fit_->nozzle_velocity_coefficient);
  fitted_table_ = std::make_unique<geometry::JetRangeTable>(*fitted_jet_, limits_.joint2_min_deg,
                                                            limits_.joint2_max_deg);
}

std::optional<double> JetLearning::elevation_correction_deg(double range_m) const {
  const auto model_theta2 = model_table_->theta2_for_range_deg(range_m);
  if (!fitted_table_) {
    if (!model_theta2) return std::nullopt;
    return 0.0;
  }
  const auto fitted_theta2 = fitted_table_->theta2_for_range_deg(range_m);
  if (!fitted_theta2 || !model_theta2) return std::nullopt;
  return *fitted_theta2 - *model_theta2;
}

void JetLearning::restore(std::vector<geometry::JetShot> shots) {
  shots.erase(std::remove_if(shots.begin(), shots.end(),
                             [](const geometry::JetShot& shot) {
                               return !shot.landing_m.allFinite() ||
                                      !std::isfinite(shot.command.theta1_deg) ||
                                      !std::isfinite(shot.command.theta2_deg);
                             }),
              shots.end());
  const auto keep = static_cast<std::size_t>(config_.max_shots);
  if (shots.size() > keep) {
    shots.erase(shots.begin(), shots.begin() + static_cast<std::ptrdiff_t>(shots.size() - keep));
  }
  shots_ = std::move(shots);
  ++revision_;
  refit();
}

void JetLearning::reset() {
  shots_.clear();
  ++revision_;
  refit();
}

}  // namespace firetrack::control
