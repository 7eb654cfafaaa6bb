#include "firetrack/control/aim_tracker.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "firetrack/geometry/aim_correction.hpp"

namespace firetrack::control {
namespace {

double median_of(std::vector<double> values) {
  const std::size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle),
                   values.end());
  return values[middle];
}

// Per axis: the points' median east and their median north.
Eigen::Vector2d median_point(const std::vector<Eigen::Vector2d>& points) {
  std::vector<double> xs;
  std::vector<double> ys;
  for (const Eigen::Vector2d& point : points) {
    xs.push_back(point.x());
    ys.push_back(point.y());
  }
  return {median_of(xs), median_of(ys)};
}

double clamp_magnitude(double value, double limit) { return std::clamp(value, -limit, limit); }

// The drift line is fitted to the last few settled windows, spanning at
// least a few seconds.
constexpr std::size_t kDriftWindows = 6;
constexpr double kMinDriftSpanS = 3.0;

// A straight line through the points over time (in time order), by least
// squares: its slope is the drift, trusted only where at least min_points
// span kMinDriftSpanS and it stands clear of the scatter of the points
// about the line (a t test at 99%) and of min_drift_mps; at most
// max_drift_mps.
Eigen::Vector2d significant_drift(const std::vector<double>& times_s,
                                  const std::vector<Eigen::Vector2d>& points,
                                  std::size_t min_points, const TrackConfig& config) {
  const std::size_t n = times_s.size();
  if (n < std::max<std::size_t>(min_points, 3) ||
      times_s.back() - times_s.front() < kMinDriftSpanS) {
    return Eigen::Vector2d::Zero();
  }
  double mean_t = 0.0;
  Eigen::Vector2d mean_point = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    mean_t += times_s[i];
    mean_point += points[i];
  }
  mean_t /= static_cast<double>(n);
  mean_point /= static_cast<double>(n);
  double spread_t = 0.0;
  Eigen::Vector2d covariance = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    spread_t += (times_s[i] - mean_t) * (times_s[i] - mean_t);
    covariance += (times_s[i] - mean_t) * (points[i] - mean_point);
  }
  if (spread_t <= 0.0) return Eigen::Vector2d::Zero();
  Eigen::Vector2d slope = covariance / spread_t;
  double residuals = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    residuals += (points[i] - mean_point - slope * (times_s[i] - mean_t)).squaredNorm();
  }
  const double standard_error =
      std::sqrt(residuals / (2.0 * static_cast<double>(n - 2)) / spread_t);
  // Student's t at 99% (two-sided) for the fit's n - 2 = 1 to 10 degrees of
  // freedom, and the last beyond.
  constexpr std::array<double, 10> kStudentT99{63.66, 9.925, 5.841, 4.604, 4.032,
                                               3.707, 3.499, 3.355, 3.250, 3.169};
  const double critical = kStudentT99[std::min(n - 3, kStudentT99.size() - 1)];
  if (slope.norm() < config.min_drift_mps || slope.norm() < critical * standard_error) {
    return Eigen::Vector2d::Zero();
  }
  if (slope.norm() > config.max_drift_mps) slope *= config.max_drift_mps / slope.norm();
  return slope;
}

}  // namespace

AimTracker::AimTracker(const TrackConfig& config) : config_(config) {}

Eigen::Vector2d AimTracker::drift_rate() const {
  std::vector<double> times_s;
  std::vector<Eigen::Vector2d> offsets_m;
  for (const TimedOffset& sample : offsets_) {
    times_s.push_back(hal::seconds(sample.at - offsets_.front().at));
    offsets_m.push_back(sample.offset_m);
  }
  // With three windows one stray point makes a slope, so it must stand far
  // clear of the scatter; with six, less far.
  return significant_drift(times_s, offsets_m, 3, config_);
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
  launched_.clear();
  last_launch_correction_.reset();
  launch_valid_after_ = settled_after;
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
  return agreed_median(landings_m_);
}

std::optional<Eigen::Vector2d> AimTracker::agreed_median(
    const std::vector<Eigen::Vector2d>& points) const {
  if (static_cast<int>(points.size()) < config_.landing_samples) return std::nullopt;
  const Eigen::Vector2d median = median_point(points);
  // Most points must agree with the median: a few stray detections (the
  // splash hidden by smoke, a glint) are outvoted, a jet still swinging is not.
  const auto agreeing = std::count_if(points.begin(), points.end(), [&](const auto& p) {
    return (p - median).norm() <= config_.max_landing_spread_m;
  });
  if (4 * agreeing < 3 * static_cast<long>(points.size())) return std::nullopt;
  return median;
}

void AimTracker::add_launched_landing(const Eigen::Vector2d& landing_m, hal::Timestamp captured,
                                      hal::Timestamp launched,
                                      const geometry::JointAngles& launched_at,
                                      double range_slope_m_per_deg) {
  // The water of the valve's opening and the pump's run-up is not the
  // jet's: as in settled_window, nothing before start()'s settling counts.
  if (captured < launch_valid_after_) return;
  if (!landing_m.allFinite() || !std::isfinite(range_slope_m_per_deg)) return;
  launched_.push_back({captured, launched, landing_m, launched_at, range_slope_m_per_deg});
  const hal::Timestamp oldest =
      captured - hal::from_seconds(std::max(config_.launch_window_s, kLaunchDriftWindowS));
  std::erase_if(launched_, [&](const LaunchedLanding& point) { return point.captured < oldest; });
}

std::optional<Eigen::Vector2d> AimTracker::referenced(const LaunchedLanding& point,
                                                      const geometry::JointAngles& command) {
  const double turn_deg = command.theta1_deg - point.launched_at.theta1_deg;
  const double raise_deg = command.theta2_deg - point.launched_at.theta2_deg;
  if (std::max(std::abs(turn_deg), std::abs(raise_deg)) > kMaxReferencedDeg) return std::nullopt;
  const double range_m = point.landing_m.norm();
  if (range_m <= 0.0) return std::nullopt;
  const double bearing_rad =
      std::atan2(point.landing_m.y(), point.landing_m.x()) + turn_deg * std::numbers::pi / 180.0;
  const double moved_range_m = range_m + point.range_slope_m_per_deg * raise_deg;
  return Eigen::Vector2d(moved_range_m * std::cos(bearing_rad),
                         moved_range_m * std::sin(bearing_rad));
}

Eigen::Vector2d AimTracker::launch_drift_mps(const geometry::JointAngles& command) const {
  if (!config_.follow_drift || launched_.empty()) return Eigen::Vector2d::Zero();
  // Bins of half a second by launch time, each its points' median: the
  // wander (1 to 3 Hz) leaves neighbouring frames alike, the bins nearly
  // independent, so the scatter about the line is an honest one.
  constexpr double kBinS = 0.5;
  const hal::Timestamp origin = launched_.front().launched;
  std::vector<std::vector<Eigen::Vector2d>> bins;
  std::vector<double> bin_times;
  for (const LaunchedLanding& point : launched_) {
    const auto moved = referenced(point, command);
    if (!moved) continue;
    const double t = hal::seconds(point.launched - origin);
    const auto bin = static_cast<std::size_t>(std::max(0.0, t / kBinS));
    if (bin >= bins.size()) {
      bins.resize(bin + 1);
      bin_times.resize(bin + 1, 0.0);
    }
    bins[bin].push_back(*moved);
    bin_times[bin] += t;
  }
  std::vector<double> ts;
  std::vector<Eigen::Vector2d> points;
  for (std::size_t bin = 0; bin < bins.size(); ++bin) {
    if (bins[bin].size() < 3) continue;
    ts.push_back(bin_times[bin] / static_cast<double>(bins[bin].size()));
    points.push_back(median_point(bins[bin]));
  }
  return significant_drift(ts, points, 5, config_);
}

std::optional<Eigen::Vector2d> AimTracker::launched_landing(
    const geometry::JointAngles& command) const {
  std::vector<Eigen::Vector2d> moved;
  if (launched_.empty()) return std::nullopt;
  const hal::Timestamp from =
      launched_.back().captured - hal::from_seconds(config_.launch_window_s);
  for (const LaunchedLanding& point : launched_) {
    if (point.captured < from) continue;
    if (const auto p = referenced(point, command)) moved.push_back(*p);
  }
  return agreed_median(moved);
}

std::optional<Eigen::Vector2d> AimTracker::current_landing(
    const geometry::JointAngles& command) const {
  return config_.loop == TrackLoop::launch_aim ? launched_landing(command) : settled_landing();
}

AimStep AimTracker::step_toward(const geometry::AimCorrection& full, double gain,
                                const Eigen::Vector2d& error_m) {
  AimStep step;
  step.error_m = error_m;
  step.drift_mps = drift_mps_;
  const double delta1 = clamp_magnitude(gain * full.delta_theta1_deg, config_.max_step_deg);
  const double delta2 = clamp_magnitude(gain * full.delta_theta2_deg, config_.max_step_deg);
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

std::optional<AimStep> AimTracker::launch_correction(const Eigen::Vector2d& fire_m,
                                                     double range_slope_m_per_deg) {
  if (launched_.empty()) return std::nullopt;
  const hal::Timestamp newest = launched_.back().captured;
  if (last_launch_correction_ &&
      newest - *last_launch_correction_ < hal::from_seconds(config_.launch_correction_period_s)) {
    return std::nullopt;
  }
  std::optional<Eigen::Vector2d> landing = launched_landing(command_);
  if (!landing) return std::nullopt;
  last_launch_correction_ = newest;
  drift_mps_ = launch_drift_mps(command_);
  if (!drift_mps_.isZero()) {
    // The window's water left about its mean launch time; the next
    // command's water leaves from now to the next correction.
    const hal::Timestamp from = newest - hal::from_seconds(config_.launch_window_s);
    double launched_s = 0.0;
    double count = 0.0;
    for (const LaunchedLanding& point : launched_) {
      if (point.captured < from) continue;
      launched_s += hal::seconds(point.launched - newest);
      count += 1.0;
    }
    const double lead_s = -launched_s / count + 0.5 * config_.launch_correction_period_s;
    *landing += drift_mps_ * lead_s;
  }
  const Eigen::Vector2d error_m = fire_m - *landing;
  if (error_m.norm() <= config_.deadband_m) return std::nullopt;
  const auto full = geometry::correction_from_ground_error(fire_m, *landing, range_slope_m_per_deg);
  if (!full) return std::nullopt;
  return step_toward(*full, config_.launch_gain, error_m);
}

std::optional<AimStep> AimTracker::correction(const Eigen::Vector2d& fire_m,
                                              double range_slope_m_per_deg,
                                              const std::optional<DriftReference>& drift) {
  if (config_.loop == TrackLoop::launch_aim)
    return launch_correction(fire_m, range_slope_m_per_deg);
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
  return step_toward(*full, config_.gain, step.error_m);
}

}  // namespace firetrack::control
