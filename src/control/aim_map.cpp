#include "firetrack/control/aim_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace firetrack::control {
namespace {

// The ground azimuth in [-180, 180), deg: the bins' azimuth, not the joint's
// (which may run over several turns).
double azimuth_deg(const Eigen::Vector2d& ground_m) {
  const double degrees = std::atan2(ground_m.y(), ground_m.x()) * 180.0 / M_PI;
  return degrees >= 180.0 ? degrees - 360.0 : degrees;
}

// a - b, wrapped into [-180, 180), deg.
double azimuth_difference_deg(double a, double b) {
  double difference = std::fmod(a - b + 180.0, 360.0);
  if (difference < 0.0) difference += 360.0;
  return difference - 180.0;
}

int bins_per_turn(double bin_deg) { return static_cast<int>(std::ceil(360.0 / bin_deg - 1e-9)); }

// Azimuth indices wrap around the turn.
int wrap_index(int index, int per_turn) { return ((index % per_turn) + per_turn) % per_turn; }

}  // namespace

AimMap::AimMap(const AimMapConfig& config) : config_(config) {
  if (!(config.azimuth_bin_deg > 0.0 && config.azimuth_bin_deg <= 180.0)) {
    throw std::invalid_argument("aim_map.azimuth_bin_deg must lie in (0, 180]");
  }
  if (!(config.range_bin_m > 0.0)) throw std::invalid_argument("aim_map.range_bin_m must be > 0");
  if (!(config.max_correction_deg >= 0.0)) {
    throw std::invalid_argument("aim_map.max_correction_deg must be >= 0");
  }
  if (config.min_samples < 1) throw std::invalid_argument("aim_map.min_samples must be >= 1");
  if (config.max_weight_samples < 1) {
    throw std::invalid_argument("aim_map.max_weight_samples must be >= 1");
  }
}

AimMapBin* AimMap::find(int azimuth_index, int range_index) {
  for (AimMapBin& bin : bins_) {
    if (bin.azimuth_index == azimuth_index && bin.range_index == range_index) return &bin;
  }
  return nullptr;
}

const AimMapBin* AimMap::find(int azimuth_index, int range_index) const {
  return const_cast<AimMap*>(this)->find(azimuth_index, range_index);
}

void AimMap::learn(const Eigen::Vector2d& ground_m, const geometry::JointAngles& correction) {
  if (!config_.enabled || !std::isfinite(correction.theta1_deg) ||
      !std::isfinite(correction.theta2_deg) || !ground_m.allFinite()) {
    return;
  }
  const int per_turn = bins_per_turn(config_.azimuth_bin_deg);
  const int azimuth_index = wrap_index(
      static_cast<int>(std::floor((azimuth_deg(ground_m) + 180.0) / config_.azimuth_bin_deg)),
      per_turn);
  const int range_index = static_cast<int>(std::floor(ground_m.norm() / config_.range_bin_m));
  AimMapBin* bin = find(azimuth_index, range_index);
  if (!bin) {
    bins_.push_back({azimuth_index, range_index, 0.0, 0.0, 0});
    std::sort(bins_.begin(), bins_.end(), [](const AimMapBin& a, const AimMapBin& b) {
      return std::pair(a.azimuth_index, a.range_index) < std::pair(b.azimuth_index, b.range_index);
    });
    bin = find(azimuth_index, range_index);
  }
  const int weight_samples = std::min(bin->samples + 1, config_.max_weight_samples);
  const double weight = 1.0 / static_cast<double>(weight_samples);
  bin->delta_theta1_deg += weight * (correction.theta1_deg - bin->delta_theta1_deg);
  bin->delta_theta2_deg += weight * (correction.theta2_deg - bin->delta_theta2_deg);
  ++bin->samples;
  ++revision_;
}

geometry::JointAngles AimMap::lookup(const Eigen::Vector2d& ground_m) const {
  geometry::JointAngles out;
  if (!config_.enabled || bins_.empty() || !ground_m.allFinite()) return out;
  const double azimuth = azimuth_deg(ground_m);
  const double range_m = ground_m.norm();
  double total_weight = 0.0;
  for (const AimMapBin& bin : bins_) {
    if (bin.samples < config_.min_samples) continue;
    // Bilinear weights on the bins' centres: a bin counts for a target
    // within one bin of its centre, fully at the centre.
    const double centre_azimuth_deg = (bin.azimuth_index + 0.5) * config_.azimuth_bin_deg - 180.0;
    const double centre_range_m = (bin.range_index + 0.5) * config_.range_bin_m;
    const double azimuth_weight =
        1.0 -
        std::abs(azimuth_difference_deg(azimuth, centre_azimuth_deg)) / config_.azimuth_bin_deg;
    const double range_weight = 1.0 - std::abs(range_m - centre_range_m) / config_.range_bin_m;
    if (azimuth_weight <= 0.0 || range_weight <= 0.0) continue;
    const double weight = azimuth_weight * range_weight;
    out.theta1_deg += weight * bin.delta_theta1_deg;
    out.theta2_deg += weight * bin.delta_theta2_deg;
    total_weight += weight;
  }
  if (total_weight <= 0.0) return {};
  out.theta1_deg /= total_weight;
  out.theta2_deg /= total_weight;
  // The bound is on the correction's size, not on each joint: an azimuth
  // step turns the nozzle by at most itself (by delta theta1 sin theta2),
  // so the angle between the model's aim and the corrected one is at most
  // this norm. Scaled, not clipped per joint, so the direction is kept.
  const double size_deg = std::hypot(out.theta1_deg, out.theta2_deg);
  if (size_deg > config_.max_correction_deg) {
    const double scale = config_.max_correction_deg / size_deg;
    out.theta1_deg *= scale;
    out.theta2_deg *= scale;
  }
  return out;
}

Eigen::Vector2d AimMap::centre_m(const AimMapBin& bin) const {
  const double azimuth_rad =
      ((bin.azimuth_index + 0.5) * config_.azimuth_bin_deg - 180.0) * M_PI / 180.0;
  const double range_m = (bin.range_index + 0.5) * config_.range_bin_m;
  return {range_m * std::cos(azimuth_rad), range_m * std::sin(azimuth_rad)};
}

void AimMap::rebase(
    const std::function<std::optional<geometry::JointAngles>(const Eigen::Vector2d&)>& shift) {
  std::vector<AimMapBin> kept;
  for (AimMapBin bin : bins_) {
    const auto by = shift(centre_m(bin));
    if (!by || !std::isfinite(by->theta1_deg) || !std::isfinite(by->theta2_deg)) continue;
    bin.delta_theta1_deg -= by->theta1_deg;
    bin.delta_theta2_deg -= by->theta2_deg;
    kept.push_back(bin);
  }
  bins_ = std::move(kept);
  ++revision_;
}

void AimMap::restore(std::vector<AimMapBin> bins) {
  const int per_turn = bins_per_turn(config_.azimuth_bin_deg);
  std::sort(bins.begin(), bins.end(), [](const AimMapBin& a, const AimMapBin& b) {
    return std::pair(a.azimuth_index, a.range_index) < std::pair(b.azimuth_index, b.range_index);
  });
  for (std::size_t i = 0; i < bins.size(); ++i) {
    const AimMapBin& bin = bins[i];
    const std::string where = "aim map bin (" + std::to_string(bin.azimuth_index) + ", " +
                              std::to_string(bin.range_index) + ")";
    if (bin.azimuth_index < 0 || bin.azimuth_index >= per_turn) {
      throw std::invalid_argument(where + ": the azimuth index lies outside one turn");
    }
    if (bin.range_index < 0) throw std::invalid_argument(where + ": a negative range index");
    if (bin.samples < 1) throw std::invalid_argument(where + ": fewer than 1 sample");
    if (!std::isfinite(bin.delta_theta1_deg) || !std::isfinite(bin.delta_theta2_deg)) {
      throw std::invalid_argument(where + ": a correction that is not finite");
    }
    if (i > 0 && bins[i - 1].azimuth_index == bin.azimuth_index &&
        bins[i - 1].range_index == bin.range_index) {
      throw std::invalid_argument(where + ": listed twice");
    }
  }
  bins_ = std::move(bins);
  ++revision_;
}

}  // namespace firetrack::control
