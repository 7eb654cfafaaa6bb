#include "firetrack/control/aim_tracker.hpp"

#include <algorithm>
#include <cmath>

#include "firetrack/geometry/aim_correction.hpp"

namespace firetrack::control {
namespace {

double median_of(std::vector<double> values) {
  const std::size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle),
                   values.end());
  return values[middle];
}

double clamp_magnitude(double value, double limit) { return std::clamp(value, -limit, limit); }

}  // namespace

AimTracker::AimTracker(const TrackConfig& config) : config_(config) {}

void AimTracker::start(const geometry::JointAngles& open_loop_command,
                       hal::Timestamp settled_after) {
  open_loop_ = command_ = open_loop_command;
  settled_after_ = settled_after;
  landings_m_.clear();
  corrections_ = 0;
}

void AimTracker::aim_changed(hal::Timestamp now, double settle_s) {
  settled_after_ = now + hal::from_seconds(settle_s);
  landings_m_.clear();
}

void AimTracker::add_landing(const Eigen::Vector2d& landing_m, hal::Timestamp captured) {
  if (captured < settled_after_ || !landing_m.allFinite()) return;
  landings_m_.push_back(landing_m);
  // Keep the most recent window only: the water wanders with pressure.
  const std::size_t window = static_cast<std::size_t>(2 * config_.landing_samples);
  if (landings_m_.size() > window) landings_m_.erase(landings_m_.begin());
}

std::optional<Eigen::Vector2d> AimTracker::settled_landing() const {
  if (static_cast<int>(landings_m_.size()) < config_.landing_samples) return std::nullopt;
  std::vector<double> xs;
  std::vector<double> ys;
  for (const Eigen::Vector2d& point : landings_m_) {
    xs.push_back(point.x());
    ys.push_back(point.y());
  }
  const Eigen::Vector2d median{median_of(xs), median_of(ys)};
  // Most points must agree with the median: a few stray detections (the
  // splash hidden by smoke, a glint) are outvoted, a jet still swinging is not.
  const auto agreeing = std::count_if(landings_m_.begin(), landings_m_.end(), [&](const auto& p) {
    return (p - median).norm() <= config_.max_landing_spread_m;
  });
  if (4 * agreeing < 3 * static_cast<long>(landings_m_.size())) return std::nullopt;
  return median;
}

std::optional<AimStep> AimTracker::correction(const Eigen::Vector2d& fire_m,
                                              double range_slope_m_per_deg) {
  const std::optional<Eigen::Vector2d> landing = settled_landing();
  if (!landing) return std::nullopt;
  AimStep step;
  step.error_m = fire_m - *landing;
  if (step.error_m.norm() <= config_.deadband_m) {
    // On target: keep watching with fresh points.
    landings_m_.clear();
    return std::nullopt;
  }
  const auto full = geometry::correction_from_ground_error(fire_m, *landing, range_slope_m_per_deg);
  if (!full) return std::nullopt;
  const double delta1 =
      clamp_magnitude(config_.gain * full->delta_theta1_deg, config_.max_step_deg);
  const double delta2 =
      clamp_magnitude(config_.gain * full->delta_theta2_deg, config_.max_step_deg);
  step.command.theta1_deg =
      open_loop_.theta1_deg + clamp_magnitude(command_.theta1_deg + delta1 - open_loop_.theta1_deg,
                                              config_.max_total_correction_deg);
  step.command.theta2_deg =
      open_loop_.theta2_deg + clamp_magnitude(command_.theta2_deg + delta2 - open_loop_.theta2_deg,
                                              config_.max_total_correction_deg);
  command_ = step.command;
  ++corrections_;
  return step;
}

}  // namespace firetrack::control
