#include "firetrack/control/aim_tracker.hpp"

#include <algorithm>
#include <array>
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

// The drift line is fitted to the last few settled windows, spanning at
// least a few seconds.
constexpr std::size_t kDriftWindows = 6;
constexpr double kMinDriftSpanS = 3.0;

}  // namespace

AimTracker::AimTracker(const TrackConfig& config) : config_(config) {}

Eigen::Vector2d AimTracker::drift_rate() const {
  // A straight line through the offsets over time, by least squares: its
  // slope is the drift, trusted only where it stands clear of the scatter
  // of the points about the line (a t test at 99%) and of the floor.
  const std::size_t n = offsets_.size();
  if (n < 3) return Eigen::Vector2d::Zero();
  const hal::Timestamp origin = offsets_.front().at;
  double mean_t = 0.0;
  Eigen::Vector2d mean_offset = Eigen::Vector2d::Zero();
  for (const TimedOffset& sample : offsets_) {
    mean_t += hal::seconds(sample.at - origin);
    mean_offset += sample.offset_m;
  }
  mean_t /= static_cast<double>(n);
  mean_offset /= static_cast<double>(n);
  double spread_t = 0.0;
  Eigen::Vector2d covariance = Eigen::Vector2d::Zero();
  for (const TimedOffset& sample : offsets_) {
    const double dt = hal::seconds(sample.at - origin) - mean_t;
    spread_t += dt * dt;
    covariance += dt * (sample.offset_m - mean_offset);
  }
  if (hal::seconds(offsets_.back().at - origin) < kMinDriftSpanS || spread_t <= 0.0) {
    return Eigen::Vector2d::Zero();
  }
  Eigen::Vector2d slope = covariance / spread_t;
  double residuals = 0.0;
  for (const TimedOffset& sample : offsets_) {
    const double dt = hal::seconds(sample.at - origin) - mean_t;
    residuals += (sample.offset_m - mean_offset - slope * dt).squaredNorm();
  }
  const double standard_error =
      std::sqrt(residuals / (2.0 * static_cast<double>(n - 2)) / spread_t);
  // Student's t at 99% (two-sided) for the fit's n - 2 degrees of freedom:
  // with three windows one stray point makes a slope, so it must stand far
  // clear of the scatter; with six, less far.
  constexpr std::array<double, 4> kStudentT99{63.66, 9.925, 5.841, 4.604};
  const double critical = kStudentT99[std::min(n - 3, kStudentT99.size() - 1)];
  if (slope.norm() < config_.min_drift_mps || slope.norm() < critical * standard_error) {
    return Eigen::Vector2d::Zero();
  }
  if (slope.norm() > config_.max_drift_mps) slope *= config_.max_drift_mps / slope.norm();
  return slope;
}

void AimTracker::start(const geometry::JointAngles& open_loop_command,
                       hal::Timestamp settled_after) {
  open_loop_ = command_ = open_loop_command;
  settled_after_ = settled_after;
  landings_m_.clear();
  landing_times_.clear();
  corrections_ = 0;
  offsets_.clear();
  drift_mps_.setZero();
}

void AimTracker::aim_changed(hal::Timestamp now, double settle_s) {
  settled_after_ = now + hal::from_seconds(settle_s);
  landings_m_.clear();
  landing_times_.clear();
}

void AimTracker::rebase(const geometry::JointAngles& command) {
  open_loop_ = command_ = command;
  ++corrections_;
  forget_drift();
}

void AimTracker::forget_drift() {
  offsets_.clear();
  drift_mps_.setZero();
}

void AimTracker::move_by(const geometry::JointAngles& delta) {
  command_.theta1_deg += delta.theta1_deg;
  command_.theta2_deg += delta.theta2_deg;
  open_loop_.theta1_deg += delta.theta1_deg;
  open_loop_.theta2_deg += delta.theta2_deg;
}

void AimTracker::shift_drift_offsets(const Eigen::Vector2d& by) {
  for (TimedOffset& sample : offsets_) sample.offset_m += by;
}

void AimTracker::add_landing(const Eigen::Vector2d& landing_m, hal::Timestamp captured) {
  if (captured < settled_after_ || !landing_m.allFinite()) return;
  landings_m_.push_back(landing_m);
  landing_times_.push_back(captured);
  // Keep the most recent window only: the water wanders with pressure.
  const std::size_t window = static_cast<std::size_t>(2 * config_.landing_samples);
  if (landings_m_.size() > window) {
    landings_m_.erase(landings_m_.begin());
    landing_times_.erase(landing_times_.begin());
  }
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
                                              double range_slope_m_per_deg,
                                              const std::optional<DriftReference>& drift) {
  const std::optional<Eigen::Vector2d> settled = settled_landing();
  if (!settled) return std::nullopt;
  Eigen::Vector2d landing = *settled;
  if (drift && config_.follow_drift) {
    // The window's middle is when the settled landing was seen.
    const hal::Timestamp seen_at =
        landing_times_.front() + (landing_times_.back() - landing_times_.front()) / 2;
    // Across a large aim change the offset also moves with the model's own
    // slope error: only windows at nearly the same aim measure a drift.
    const double aim_change_deg =
        std::max(std::abs(command_.theta1_deg - offsets_command_.theta1_deg),
                 std::abs(command_.theta2_deg - offsets_command_.theta2_deg));
    if (aim_change_deg > config_.drift_max_aim_change_deg) offsets_.clear();
    offsets_command_ = command_;
    if (offsets_.empty() || seen_at > offsets_.back().at) {
      offsets_.push_back({seen_at, *settled - drift->predicted_landing_m});
      if (offsets_.size() > kDriftWindows) offsets_.erase(offsets_.begin());
    }
    drift_mps_ = drift_rate();
    const double lead_s = hal::seconds(drift->now - seen_at) + drift->lead_s;
    landing += drift_mps_ * lead_s;
  }
  AimStep step;
  step.error_m = fire_m - landing;
  step.drift_mps = drift_mps_;
  if (step.error_m.norm() <= config_.deadband_m) {
    // On target: keep watching with fresh points.
    landings_m_.clear();
    landing_times_.clear();
    return std::nullopt;
  }
  const auto full = geometry::correction_from_ground_error(fire_m, landing, range_slope_m_per_deg);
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
