#include "fire_cells.hpp"

#include <algorithm>
#include <cmath>

namespace firetrack::sim::physics {
namespace {

// Cells across the ignition diameter, and across the largest one at most
// and at least: fine enough that a splash's edge falls across a small pan,
// few enough to step every fire at the water's rate.
constexpr double kCellsAcrossIgnition = 8.0;
constexpr double kMaxCellsAcross = 64.0;
constexpr double kMinCellsAcross = 16.0;
// A part holds at most this many doses: soaked, it stays out longer, but
// not for ever.
constexpr double kMaxDoses = 2.0;
// Dry to this share of the dose, a part next to flames burns again.
constexpr double kReigniteShare = 0.5;

}  // namespace

FireCells::FireCells(const FireParameters& parameters) : parameters_(parameters) {
  const double largest_m = std::max(parameters_.max_diameter_m, parameters_.diameter_m);
  cell_m_ = std::clamp(parameters_.diameter_m / kCellsAcrossIgnition, largest_m / kMaxCellsAcross,
                       largest_m / kMinCellsAcross);
  const double largest_radius_m = 0.5 * largest_m;
  half_side_ = static_cast<int>(std::ceil(largest_radius_m / cell_m_));
  const int side = 2 * half_side_ + 1;
  cell_at_.assign(static_cast<std::size_t>(side * side), -1);
  was_burning_.assign(cell_at_.size(), false);
  for (int row = -half_side_; row <= half_side_; ++row) {
    for (int column = -half_side_; column <= half_side_; ++column) {
      const Eigen::Vector2d offset(column * cell_m_, row * cell_m_);
      // The centre cell always: a fire smaller than a cell is still a fire.
      if (offset.norm() > largest_radius_m && (row != 0 || column != 0)) continue;
      Cell cell;
      cell.centre_m = parameters_.centre_m + offset;
      cell.radius_m = offset.norm();
      cell.column = column;
      cell.row = row;
      cell_at_[static_cast<std::size_t>((row + half_side_) * side + column + half_side_)] =
          static_cast<int>(cells_.size());
      cells_.push_back(cell);
    }
  }
}

void FireCells::ignite() {
  front_radius_m_ = std::max(front_radius_m_, 0.5 * parameters_.diameter_m);
  for (Cell& cell : cells_) {
    cell.water = 0.0;
    cell.wetted = false;
    cell.state = cell.radius_m <= front_radius_m_ ? State::burning : State::unreached;
  }
  count();
}

bool FireCells::burning_next_to(const Cell& cell) const {
  const int side = 2 * half_side_ + 1;
  for (int row = cell.row - 1; row <= cell.row + 1; ++row) {
    for (int column = cell.column - 1; column <= cell.column + 1; ++column) {
      if (std::abs(row) > half_side_ || std::abs(column) > half_side_) continue;
      if (was_burning_[static_cast<std::size_t>((row + half_side_) * side + column + half_side_)]) {
        return true;
      }
    }
  }
  return false;
}

void FireCells::step(double dt_s, const WaterFootprint& water) {
  const FireParameters& p = parameters_;
  const int side = 2 * half_side_ + 1;
  for (const Cell& cell : cells_) {
    was_burning_[static_cast<std::size_t>((cell.row + half_side_) * side + cell.column +
                                          half_side_)] = cell.state == State::burning;
  }
  const double drying = std::exp(-dt_s / p.reheat_s);
  const double most = kMaxDoses * p.dose;
  if (burning())
    front_radius_m_ = std::min(front_radius_m_ + p.growth_mps * dt_s,
                               0.5 * std::max(p.max_diameter_m, p.diameter_m));
  const double cell_area_m2 = cell_m_ * cell_m_;
  water_on_flames_lpm_ = 0.0;
  wetted_burning_area_m2_ = 0.0;
  Eigen::Vector2d water_centre_sum = Eigen::Vector2d::Zero();
  for (Cell& cell : cells_) {
    const double rate = application_rate_lpm_per_m2(water, cell.centre_m);
    if (cell.state == State::burning && rate > 0.0) {
      water_on_flames_lpm_ += rate * cell_area_m2;
      wetted_burning_area_m2_ += cell_area_m2;
      water_centre_sum += rate * cell_area_m2 * cell.centre_m;
    }
    cell.wetted = rate > 0.0 && rate >= p.required_rate_lpm_per_m2;
    if (cell.wetted) {
      cell.water = std::min(most, cell.water + (p.dose_is_seconds ? dt_s : rate * dt_s / 60.0));
    } else {
      cell.water *= drying;
    }
    switch (cell.state) {
      case State::unreached:
        // The front reaches it: it catches unless the water got there first.
        if (cell.radius_m <= front_radius_m_) {
          cell.state = cell.water >= kReigniteShare * p.dose ? State::out : State::burning;
        }
        break;
      case State::burning:
        if (cell.water >= p.dose) cell.state = State::out;
        break;
      case State::out:
        if (cell.water < kReigniteShare * p.dose && burning_next_to(cell)) {
          cell.state = State::burning;
        }
        break;
    }
  }
  water_on_flames_m_ = water_on_flames_lpm_ > 0.0
                           ? Eigen::Vector2d(water_centre_sum / water_on_flames_lpm_)
                           : parameters_.centre_m;
  count();
}

void FireCells::count() {
  burning_cells_ = 0;
  front_cells_ = 0;
  for (const Cell& cell : cells_) {
    if (cell.state == State::burning) ++burning_cells_;
    if (cell.state != State::unreached) ++front_cells_;
  }
}

double FireCells::burning_area_m2() const {
  return static_cast<double>(burning_cells_) * cell_m_ * cell_m_;
}

double FireCells::wetted_fraction() const {
  if (front_cells_ == 0) return 0.0;
  std::size_t wetted = 0;
  for (const Cell& cell : cells_) {
    if (cell.state != State::unreached && cell.wetted) ++wetted;
  }
  return static_cast<double>(wetted) / static_cast<double>(front_cells_);
}

double FireCells::out_fraction() const {
  if (front_cells_ == 0) return 0.0;
  return static_cast<double>(front_cells_ - burning_cells_) / static_cast<double>(front_cells_);
}

Eigen::Vector2d FireCells::burning_centroid_m() const {
  if (burning_cells_ == 0) return parameters_.centre_m;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const Cell& cell : cells_) {
    if (cell.state == State::burning) sum += cell.centre_m;
  }
  return sum / static_cast<double>(burning_cells_);
}

double FireCells::knockdown() const {
  if (burning_cells_ == 0) return 0.0;
  double sum = 0.0;
  for (const Cell& cell : cells_) {
    if (cell.state == State::burning) sum += std::min(1.0, cell.water / parameters_.dose);
  }
  return sum / static_cast<double>(burning_cells_);
}

std::optional<FireCells::State> FireCells::state_at(const Eigen::Vector2d& point_m) const {
  const Eigen::Vector2d offset = (point_m - parameters_.centre_m) / cell_m_;
  const int column = static_cast<int>(std::lround(offset.x()));
  const int row = static_cast<int>(std::lround(offset.y()));
  if (std::abs(row) > half_side_ || std::abs(column) > half_side_) return std::nullopt;
  const int side = 2 * half_side_ + 1;
  const int index =
      cell_at_[static_cast<std::size_t>((row + half_side_) * side + column + half_side_)];
  if (index < 0) return std::nullopt;
  return cells_[static_cast<std::size_t>(index)].state;
}

}  // namespace firetrack::sim::physics
