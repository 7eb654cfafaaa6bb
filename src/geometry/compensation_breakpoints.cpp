#include "firetrack/geometry/compensation_breakpoints.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "firetrack/geometry/angles.hpp"

namespace firetrack::geometry {

namespace {

constexpr double kScanStepDeg = 0.25;
constexpr int kGoldenSteps = 40;
constexpr int kMaxTurns = 50;
constexpr double kSettledMoveDeg = 1e-6;
constexpr double kInfeasible = std::numeric_limits<double>::infinity();

class Search {
 public:
  Search(std::span<const CompensationShot> shots, double height_m, const BreakpointSearch& search)
      : shots_(shots), height_m_(height_m), search_(search) {
    for (const CompensationShot& shot : shots) {
      line_of_sight_deg_.push_back(
          degrees_from_radians(std::atan(shot.landing_range_m / height_m)));
    }
  }

  // Lines of sight in segment `segment` of `breakpoints`; the last runs on.
  int shots_in_segment(const std::vector<double>& breakpoints, std::size_t segment) const {
    const bool is_last = segment + 2 == breakpoints.size();
    return static_cast<int>(
        std::count_if(line_of_sight_deg_.begin(), line_of_sight_deg_.end(), [&](double sight_deg) {
          return sight_deg >= breakpoints[segment] &&
                 (is_last || sight_deg < breakpoints[segment + 1]);
        }));
  }

  // Why breakpoint `index` cannot sit where it is, if it cannot.
  std::optional<CompensationProblem> crowding(const std::vector<double>& breakpoints,
                                              std::size_t index) const {
    for (std::size_t segment = index == 0 ? 0 : index - 1; segment <= index; ++segment) {
      const int count = shots_in_segment(breakpoints, segment);
      if (count >= search_.min_shots_per_segment) continue;
      const bool is_last = segment + 2 == breakpoints.size();
      return CompensationProblem{
          .kind = CompensationProblem::Kind::segment_crowded,
          .index = index,
          .segment = segment,
          .count = static_cast<std::size_t>(count),
          .expected = static_cast<std::size_t>(search_.min_shots_per_segment),
          .from_deg = breakpoints[segment],
          .to_deg = is_last ? std::numeric_limits<double>::infinity() : breakpoints[segment + 1]};
    }
    return std::nullopt;
  }

  // The interval breakpoint `index` may move in, with the others held.
  std::pair<double, double> interval(const std::vector<double>& breakpoints,
                                     std::size_t index) const {
    const double low = index == 0 ? 0.0 : breakpoints[index - 1] + search_.min_gap_deg;
    return {low, breakpoints[index + 1] - search_.min_gap_deg};
  }

  // The slopes' RMS residual with breakpoint `index` at `value_deg`.
  double rms_with(std::vector<double>& breakpoints, std::size_t index, double value_deg) const {
    const double kept = breakpoints[index];
    breakpoints[index] = value_deg;
    double rms = kInfeasible;
    if (!crowding(breakpoints, index)) {
      const auto fit = fit_compensation_slopes(shots_, height_m_, breakpoints);
      if (fit) rms = fit->rms_residual_deg;
    }
    breakpoints[index] = kept;
    return rms;
  }

  // Places breakpoint `index` at its best value with the others held.
  double place(std::vector<double>& breakpoints, std::size_t index) const {
    const auto [low, high] = interval(breakpoints, index);
    double best_deg = breakpoints[index];
    double best_rms = rms_with(breakpoints, index, best_deg);
    for (double value = low; value <= high + 1e-12; value += kScanStepDeg) {
      const double candidate = std::min(value, high);
      if (const double rms = rms_with(breakpoints, index, candidate); rms < best_rms) {
        best_rms = rms;
        best_deg = candidate;
      }
    }
    // Golden section about the best scanned value: within one step the
    // residual is smooth unless a line of sight is crossed.
    const double golden = (std::sqrt(5.0) - 1.0) / 2.0;
    double a = std::max(low, best_deg - kScanStepDeg);
    double b = std::min(high, best_deg + kScanStepDeg);
    double c = b - golden * (b - a);
    double d = a + golden * (b - a);
    double rms_c = rms_with(breakpoints, index, c);
    double rms_d = rms_with(breakpoints, index, d);
    for (int step = 0; step < kGoldenSteps; ++step) {
      if (rms_c < rms_d) {
        b = d;
        d = c;
        rms_d = rms_c;
        c = b - golden * (b - a);
        rms_c = rms_with(breakpoints, index, c);
      } else {
        a = c;
        c = d;
        rms_c = rms_d;
        d = a + golden * (b - a);
        rms_d = rms_with(breakpoints, index, d);
      }
    }
    if (rms_c < best_rms) {
      best_rms = rms_c;
      best_deg = c;
    }
    if (rms_d < best_rms) best_deg = d;
    const double moved = std::abs(best_deg - breakpoints[index]);
    breakpoints[index] = best_deg;
    return moved;
  }

 private:
  std::span<const CompensationShot> shots_;
  double height_m_;
  const BreakpointSearch& search_;
  std::vector<double> line_of_sight_deg_;
};

}  // namespace

Expected<CompensationBreakpointFit, CompensationProblem> fit_compensation_breakpoints(
    std::span<const CompensationShot> shots, double height_m,
    std::span<const double> start_breakpoints_deg, const BreakpointSearch& search) {
  // The slopes' fit checks the breakpoints, the height and the shots.
  const auto start = fit_compensation_slopes(shots, height_m, start_breakpoints_deg);
  if (!start) return unexpected(start.error());
  if (!(search.min_gap_deg > 0.0) || search.min_shots_per_segment < 1) {
    return unexpected(CompensationProblem{.kind = CompensationProblem::Kind::search_not_valid});
  }
  std::vector<double> breakpoints(start_breakpoints_deg.begin(), start_breakpoints_deg.end());
  if (search.free_indices.empty()) {
    return CompensationBreakpointFit{breakpoints, *start, start->rms_residual_deg};
  }
  std::vector<std::size_t> free_indices = search.free_indices;
  std::sort(free_indices.begin(), free_indices.end());
  free_indices.erase(std::unique(free_indices.begin(), free_indices.end()), free_indices.end());
  const Search scan(shots, height_m, search);
  for (const std::size_t index : free_indices) {
    if (index + 1 >= breakpoints.size()) {
      return unexpected(CompensationProblem{
          .kind = index + 1 == breakpoints.size() ? CompensationProblem::Kind::breakpoint_is_last
                                                  : CompensationProblem::Kind::breakpoint_missing,
          .index = index});
    }
    if (const auto problem = scan.crowding(breakpoints, index)) return unexpected(*problem);
    const auto [low, high] = scan.interval(breakpoints, index);
    if (!(low <= high)) {
      return unexpected(
          CompensationProblem{.kind = CompensationProblem::Kind::breakpoint_without_room,
                              .index = index,
                              .gap_deg = search.min_gap_deg});
    }
  }
  for (int turn = 0; turn < kMaxTurns; ++turn) {
    double largest_move_deg = 0.0;
    for (const std::size_t index : free_indices) {
      largest_move_deg = std::max(largest_move_deg, scan.place(breakpoints, index));
    }
    if (largest_move_deg < kSettledMoveDeg) break;
  }
  auto fit = fit_compensation_slopes(shots, height_m, breakpoints);
  if (!fit) return unexpected(fit.error());
  return CompensationBreakpointFit{breakpoints, *fit, start->rms_residual_deg};
}

}  // namespace firetrack::geometry
