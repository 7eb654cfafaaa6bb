#pragma once
// The water the jet leaves on the ground: a map in ground cells of the
// water on the surface, which the world adds to from where the water falls
// (physics::WaterFootprint, the same water the fires get) and which dries
// at a steady rate. Water beyond what the surface holds runs off or soaks
// in. The visible camera sees the wet ground darker (src/sim/render), so a
// reference kept minutes ago differs from the ground now where the jet has
// been.

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>

#include "fire_water.hpp"
#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/scene_renderer.hpp"

namespace firetrack::sim::physics {

class WetGround {
 public:
  // The map's cells: finer than the smallest splash (0.8 m across at 20 m).
  static constexpr double kCellM = 0.25;
  // The ground looks fully wet while at least this film lies on it, and
  // lightens in proportion below it: a surface looks wet as long as a film
  // fills its roughness (chosen: a tenth of a millimetre, the roughness of
  // paving and packed soil).
  static constexpr double kDarkFilmMm = 0.1;

  explicit WetGround(const ScenarioGround& ground);

  // The water landing over the dt_s ending at t_s.
  void add(const WaterFootprint& water, double t_s, double dt_s);
  // The water on the surface at a point at t_s (not before the last add), mm.
  double water_mm(const Eigen::Vector2d& point_m, double t_s) const;
  // How wet it looks there: 0 dry .. 1 soaked.
  double wetness(const Eigen::Vector2d& point_m, double t_s) const;
  // Every cell ever wetted (with a dry border, so that a patch's edge
  // fades), for the renderer.
  RenderedWetGround rendered(double t_s) const;

 private:
  struct Cell {
    double water_mm = 0.0;
    double at_s = 0.0;  // when water_mm was set
  };
  static std::int64_t key(int column, int row);
  double water_now_mm(const Cell& cell, double t_s) const;
  double look(double water_mm) const;

  ScenarioGround ground_;
  std::unordered_map<std::int64_t, Cell> cells_;
  bool any_ = false;
  int min_column_ = 0, max_column_ = 0, min_row_ = 0, max_row_ = 0;
};

}  // namespace firetrack::sim::physics
