#pragma once
// Wetting an area fire whole ([control.sweep], docs/algorithms.md). What
// burns goes out part by part where it gets its dose of water, and a part
// left to dry next to flames burns again; a splash held on the centre of a
// fire wider than the splash leaves its rim burning for ever, and water
// spread thinly over all of a large fire dries before it is enough. So the
// water moves over the fire as a front: from the fire's near edge to its
// far edge in stations a fraction of a splash apart, each station's width
// across the line of sight covered by alternating between points side by
// side. Behind the front what was put out borders only what was put out;
// then back again, and on until the flame is gone.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "firetrack/control/control_config.hpp"
#include "firetrack/hal/clock.hpp"

namespace firetrack::control {

// One aim point of the path, in the fire's own axes: along = away from the
// robot along the line of sight, across = to its left; from the fire's
// centre, m.
struct SweepPoint {
  double along_m = 0.0;
  double across_m = 0.0;
  double dwell_s = 0.0;  // the water stays aimed here this long
  std::size_t station = 0;
};

// The path over a fire of fire_radius_m with a splash that wets
// wetted_radius_m about its aim point: stations from the near edge to the
// far edge (station_step_share of the wetted radius apart, the first and
// last half a wetted radius inside the edge), at each the points across
// that cover its chord (1.6 wetted radii apart at most, the outer ones half
// a wetted radius inside the edge), alternated every dwell_s for about
// station_s; then the stations back toward the near edge (without
// repeating the end ones). A fire of at most min_radius_share wetted radii:
// its centre alone.
// Empty for a radius or dwell that is not positive and finite.
std::vector<SweepPoint> sweep_path(double fire_radius_m, double wetted_radius_m,
                                   const SweepConfig& config);

// The radius the water is taken to wet about its aim point at this range.
double wetted_radius_at_m(const SweepConfig& config, double range_m);

class SprayPattern {
 public:
  explicit SprayPattern(const SweepConfig& config) : config_(config) {}

  // No pattern: the water on the fire's centre.
  void reset();
  // The water is on a fire of this radius whose centre lies at `centre_m`
  // from the robot: from `now` on the water follows its path, starting at
  // the near edge. Nothing where one splash covers the fire or the sweep is
  // disabled. True where a pattern started.
  bool start(double fire_radius_m, const Eigen::Vector2d& centre_m, hal::Timestamp now);
  // The fire was seen wider: the path covers the new radius, from the
  // station the front has reached, its point aimed from `now`. Never
  // narrower.
  void widen(double fire_radius_m, hal::Timestamp now);

  bool active() const { return path_.size() > 1; }
  // Where the water goes now, from the fire's centre, on the ground; zero
  // without a pattern.
  Eigen::Vector2d offset_m() const;
  const std::vector<SweepPoint>& path() const { return path_; }
  std::size_t index() const { return index_; }
  double fire_radius_m() const { return fire_radius_m_; }

  // The water has been aimed at the current point for its dwell; the path's
  // first point (once a round) for at least `measure_dwell_s`, so that the
  // closed loop measures the aim's error there.
  bool due(hal::Timestamp now, double measure_dwell_s) const;
  // On to the next point (the first again after the last), aimed from `now`.
  void next(hal::Timestamp now);

 private:
  SweepConfig config_;
  std::vector<SweepPoint> path_;
  std::size_t index_ = 0;
  hal::Timestamp aimed_at_;
  double fire_radius_m_ = 0.0;
  double wetted_radius_m_ = 0.0;
  Eigen::Vector2d along_unit_ = Eigen::Vector2d::UnitX();
};

}  // namespace firetrack::control
