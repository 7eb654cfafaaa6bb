#pragma once
// A fire's area as a grid of cells, each burning, put out or not yet
// reached, each holding its own water. Water counts only where it falls at
// the required application rate or more (below it the fire boils it off);
// a part goes out once it holds the dose; a part the water has left dries
// over the re-heating time constant and, dry to half the dose next to
// flames, burns again. The burning front spreads outward at the growth rate
// up to the largest diameter, into any part not already wet.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "fire_water.hpp"

namespace firetrack::sim::physics {

struct FireParameters {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double diameter_m = 0.5;      // burning at ignition
  double max_diameter_m = 1.0;  // the front stops here
  double growth_mps = 0.0;      // the front's radius grows this fast while any part burns
  double required_rate_lpm_per_m2 = 0.0;
  // What puts a part out: litres per square metre arriving at the required
  // rate or more; or, dose_is_seconds, seconds of such water whatever its
  // rate (the deprecated extinguish_dose_s).
  double dose = 1.0;
  bool dose_is_seconds = false;
  double reheat_s = 900.0;  // a part left dry loses its water with this time constant
};

class FireCells {
 public:
  enum class State : std::uint8_t { unreached, burning, out };

  explicit FireCells(const FireParameters& parameters);

  // Every part inside the front burns and is dry; the front is at least the
  // ignition diameter.
  void ignite();
  void step(double dt_s, const WaterFootprint& water);

  bool burning() const { return burning_cells_ > 0; }
  double front_diameter_m() const { return 2.0 * front_radius_m_; }
  double cell_size_m() const { return cell_m_; }
  double burning_area_m2() const;
  // Shares of the area inside the front: now getting water at the required
  // rate or more, and put out.
  double wetted_fraction() const;
  double out_fraction() const;
  // The burning parts' centre; the fire's centre when none burns.
  Eigen::Vector2d burning_centroid_m() const;
  // The water the burning parts hold over the dose, on average (0 to 1).
  double knockdown() const;
  // The last step's water on the parts burning as it began: litres per
  // minute, the area it fell on, and its centre (the fire's centre when
  // none fell on flames).
  double water_on_flames_lpm() const { return water_on_flames_lpm_; }
  double wetted_burning_area_m2() const { return wetted_burning_area_m2_; }
  Eigen::Vector2d water_on_flames_m() const { return water_on_flames_m_; }
  // The state of the part at a ground point; nullopt outside the fuel.
  std::optional<State> state_at(const Eigen::Vector2d& point_m) const;

 private:
  struct Cell {
    Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
    double radius_m = 0.0;  // from the fire's centre
    int column = 0;
    int row = 0;
    State state = State::unreached;
    double water = 0.0;   // litres per square metre, or seconds (dose_is_seconds)
    bool wetted = false;  // this step's water came at the required rate or more
  };
  // A burning part among the eight around the cell, as the step began.
  bool burning_next_to(const Cell& cell) const;
  void count();

  FireParameters parameters_;
  double cell_m_ = 0.1;
  int half_side_ = 0;              // the grid runs from -half_side_ to +half_side_ cells
  std::vector<Cell> cells_;        // the fuel: the cells inside the largest diameter
  std::vector<int> cell_at_;       // grid position -> index in cells_, -1 outside the fuel
  std::vector<bool> was_burning_;  // by grid position
  double front_radius_m_ = 0.0;
  std::size_t burning_cells_ = 0;
  std::size_t front_cells_ = 0;
  double water_on_flames_lpm_ = 0.0;
  double wetted_burning_area_m2_ = 0.0;
  Eigen::Vector2d water_on_flames_m_ = Eigen::Vector2d::Zero();
};

}  // namespace firetrack::sim::physics
