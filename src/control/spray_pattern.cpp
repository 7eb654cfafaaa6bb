#include "firetrack/control/spray_pattern.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace firetrack::control {
namespace {

// The outermost points lie this share of the wetted radius inside the
// fire's edge; points across a station at most this many wetted radii apart.
constexpr double kEdgeInsetShare = 0.5;
constexpr double kAcrossSpacingShare = 1.6;

struct Station {
  double along_m = 0.0;
  std::vector<double> across_m;
};

// The points across the chord of the fire at a station: the widest chord
// within half a step of it, so that its band is covered to the edge.
Station station_at(double along_m, double step_m, double fire_radius_m, double wetted_m) {
  Station station;
  station.along_m = along_m;
  const double nearest_centre_m = std::max(0.0, std::abs(along_m) - 0.5 * step_m);
  const double half_chord_m =
      std::sqrt(std::max(0.0, fire_radius_m * fire_radius_m - nearest_centre_m * nearest_centre_m));
  const double outer_m = half_chord_m - kEdgeInsetShare * wetted_m;
  if (outer_m <= 0.0) {
    station.across_m = {0.0};
    return station;
  }
  const int gaps = static_cast<int>(std::ceil(2.0 * outer_m / (kAcrossSpacingShare * wetted_m)));
  for (int i = 0; i <= gaps; ++i) {
    station.across_m.push_back(gaps == 0 ? 0.0 : -outer_m + 2.0 * outer_m * i / gaps);
  }
  return station;
}

void add_station(const Station& station, std::size_t index, const SweepConfig& config,
                 std::vector<SweepPoint>& path) {
  if (station.across_m.size() == 1) {
    path.push_back({station.along_m, station.across_m[0], config.station_s, index});
    return;
  }
  // Round the points as often as the station's time allows, at least once,
  // each visit dwell_s.
  const double round_s = config.dwell_s * static_cast<double>(station.across_m.size());
  const int rounds = std::max(1, static_cast<int>(std::lround(config.station_s / round_s)));
  for (int round = 0; round < rounds; ++round) {
    for (const double across_m : station.across_m) {
      path.push_back({station.along_m, across_m, config.dwell_s, index});
    }
  }
}

}  // namespace

std::vector<SweepPoint> sweep_path(double fire_radius_m, double wetted_radius_m,
                                   const SweepConfig& config) {
  if (!std::isfinite(fire_radius_m) || !(fire_radius_m > 0.0) || !std::isfinite(wetted_radius_m) ||
      !(wetted_radius_m > 0.0) || !std::isfinite(config.dwell_s) || !(config.dwell_s > 0.0) ||
      !std::isfinite(config.station_s) || !(config.station_s > 0.0) ||
      !(config.station_step_share > 0.0)) {
    return {};
  }
  if (fire_radius_m <= config.min_radius_share * wetted_radius_m) {
    return {{0.0, 0.0, config.station_s, 0}};
  }
  // Stations evenly from the near edge to the far edge, at most a step apart.
  const double end_m = std::max(0.0, fire_radius_m - kEdgeInsetShare * wetted_radius_m);
  const double most_step_m = config.station_step_share * wetted_radius_m;
  const int steps = std::max(1, static_cast<int>(std::ceil(2.0 * end_m / most_step_m)));
  const double step_m = 2.0 * end_m / steps;
  std::vector<Station> stations;
  for (int k = 0; k <= steps; ++k) {
    stations.push_back(station_at(-end_m + step_m * k, step_m, fire_radius_m, wetted_radius_m));
  }
  std::vector<SweepPoint> path;
  for (std::size_t k = 0; k < stations.size(); ++k) add_station(stations[k], k, config, path);
  // And back, the far and near stations not twice in a row.
  for (std::size_t k = stations.size() - 1; k-- > 1;) add_station(stations[k], k, config, path);
  return path;
}

double wetted_radius_at_m(const SweepConfig& config, double range_m) {
  return config.wetted_radius_m + config.wetted_radius_per_m * std::max(range_m, 0.0);
}

void SprayPattern::reset() {
  path_.clear();
  index_ = 0;
  fire_radius_m_ = 0.0;
}

bool SprayPattern::start(double fire_radius_m, const Eigen::Vector2d& centre_m,
                         hal::Timestamp now) {
  reset();
  if (!config_.enabled || !centre_m.allFinite() || !(centre_m.norm() > 0.0)) return false;
  along_unit_ = centre_m.normalized();
  wetted_radius_m_ = wetted_radius_at_m(config_, centre_m.norm());
  path_ = sweep_path(fire_radius_m, wetted_radius_m_, config_);
  fire_radius_m_ = fire_radius_m;
  aimed_at_ = now;
  if (!active()) reset();
  return active();
}

void SprayPattern::widen(double fire_radius_m, hal::Timestamp now) {
  if (!active() || !(fire_radius_m > fire_radius_m_)) return;
  std::vector<SweepPoint> path = sweep_path(fire_radius_m, wetted_radius_m_, config_);
  if (path.size() <= 1) return;
  // Go on from the first point of the new path at the station the front
  // had reached, going the same way.
  const SweepPoint& was = path_[index_];
  const bool going_out = index_ + 1 < path_.size() && path_[index_ + 1].station >= was.station;
  std::size_t resume = 0;
  double best_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const bool same_way =
        i + 1 < path.size() && (path[i + 1].station >= path[i].station) == going_out;
    const double gap_m = std::abs(path[i].along_m - was.along_m);
    if (same_way && gap_m < best_m - 1e-9) {
      best_m = gap_m;
      resume = i;
    }
  }
  path_ = std::move(path);
  index_ = resume;
  fire_radius_m_ = fire_radius_m;
  // A new point: its dwell from now.
  aimed_at_ = now;
}

Eigen::Vector2d SprayPattern::offset_m() const {
  if (!active()) return Eigen::Vector2d::Zero();
  const SweepPoint& point = path_[index_];
  const Eigen::Vector2d across_unit(-along_unit_.y(), along_unit_.x());
  return point.along_m * along_unit_ + point.across_m * across_unit;
}

bool SprayPattern::due(hal::Timestamp now, double measure_dwell_s) const {
  if (!active()) return false;
  const double dwell_s =
      index_ == 0 ? std::max(measure_dwell_s, path_[index_].dwell_s) : path_[index_].dwell_s;
  return now - aimed_at_ >= hal::from_seconds(dwell_s);
}

void SprayPattern::next(hal::Timestamp now) {
  if (!active()) return;
  index_ = (index_ + 1) % path_.size();
  aimed_at_ = now;
}

}  // namespace firetrack::control
