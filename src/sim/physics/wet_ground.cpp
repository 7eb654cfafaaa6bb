#include "wet_ground.hpp"

#include <algorithm>
#include <cmath>

namespace firetrack::sim::physics {
namespace {

constexpr double kSecondsPerHour = 3600.0;

int cell_of(double coordinate_m) {
  return static_cast<int>(std::lround(coordinate_m / WetGround::kCellM));
}

}  // namespace

WetGround::WetGround(const ScenarioGround& ground) : ground_(ground) {}

std::int64_t WetGround::key(int column, int row) {
  return (static_cast<std::int64_t>(row) << 32) ^ static_cast<std::uint32_t>(column);
}

double WetGround::water_now_mm(const Cell& cell, double t_s) const {
  const double dried_mm =
      ground_.drying_mm_per_h * std::max(t_s - cell.at_s, 0.0) / kSecondsPerHour;
  return std::max(cell.water_mm - dried_mm, 0.0);
}

double WetGround::look(double water_mm) const { return std::min(water_mm / kDarkFilmMm, 1.0); }

void WetGround::add(const WaterFootprint& water, double t_s, double dt_s) {
  if (!water.landing || !(water.radius_m > 0.0) || !(dt_s > 0.0)) return;
  const double reach_m = water.radius_m + kCellM;
  const int column0 = cell_of(water.centre_m.x() - reach_m);
  const int column1 = cell_of(water.centre_m.x() + reach_m);
  const int row0 = cell_of(water.centre_m.y() - reach_m);
  const int row1 = cell_of(water.centre_m.y() + reach_m);
  for (int row = row0; row <= row1; ++row) {
    for (int column = column0; column <= column1; ++column) {
      const Eigen::Vector2d centre_m(column * kCellM, row * kCellM);
      // L/(m^2 min) is mm/min.
      const double rate_mm_per_min = application_rate_lpm_per_m2(water, centre_m);
      if (!(rate_mm_per_min > 0.0)) continue;
      Cell& cell = cells_[key(column, row)];
      cell.water_mm =
          std::min(water_now_mm(cell, t_s) + rate_mm_per_min * dt_s / 60.0, ground_.water_held_mm);
      cell.at_s = t_s;
      if (!any_) {
        min_column_ = max_column_ = column;
        min_row_ = max_row_ = row;
        any_ = true;
      }
      min_column_ = std::min(min_column_, column);
      max_column_ = std::max(max_column_, column);
      min_row_ = std::min(min_row_, row);
      max_row_ = std::max(max_row_, row);
    }
  }
}

double WetGround::water_mm(const Eigen::Vector2d& point_m, double t_s) const {
  const auto cell = cells_.find(key(cell_of(point_m.x()), cell_of(point_m.y())));
  return cell == cells_.end() ? 0.0 : water_now_mm(cell->second, t_s);
}

double WetGround::wetness(const Eigen::Vector2d& point_m, double t_s) const {
  return look(water_mm(point_m, t_s));
}

RenderedWetGround WetGround::rendered(double t_s) const {
  RenderedWetGround map;
  map.cell_m = kCellM;
  if (!any_) return map;
  const int column0 = min_column_ - 1;
  const int row0 = min_row_ - 1;
  const int columns = max_column_ - min_column_ + 3;
  const int rows = max_row_ - min_row_ + 3;
  map.origin_m = {column0 * kCellM, row0 * kCellM};
  map.wetness.create(rows, columns, CV_32F);
  bool wet = false;
  for (int r = 0; r < rows; ++r) {
    auto* out = map.wetness.ptr<float>(r);
    for (int c = 0; c < columns; ++c) {
      const auto cell = cells_.find(key(column0 + c, row0 + r));
      out[c] =
          cell == cells_.end() ? 0.0F : static_cast<float>(look(water_now_mm(cell->second, t_s)));
      wet = wet || out[c] > 0.0F;
    }
  }
  if (!wet) map.wetness.release();
  return map;
}

}  // namespace firetrack::sim::physics
