#pragma once
// Test shots with a known answer: for each line of sight, the command that
// the true compensation gives, and the landing point exactly on that line of
// sight (the compensation model is the forward model here).

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <vector>

#include "firetrack/app/calibration/shots_fit.hpp"
#include "firetrack/app/config/config.hpp"
#include "firetrack/app/wiring/geometry_model.hpp"
#include "firetrack/geometry/compensation.hpp"

namespace firetrack::app::calibration::shots_testing {

inline const std::filesystem::path kSimConfig =
    std::filesystem::path(FIRETRACK_SOURCE_DIR) / "config" / "sim.toml";

inline double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

struct KnownCompensation {
  std::vector<double> breakpoints_deg{0.0, 35.0, 50.0, 55.0, 60.0, 65.0};
  std::vector<double> slopes{0.1, 0.2, 0.45, 0.25, 1.1};
};

// Lines of sight from `first_deg` to `last_deg` in `step_deg`, at azimuth
// `azimuth_deg`; range noise (metres, standard deviation) from a fixed seed.
inline std::vector<TestShot> simulated_shots(const FiretrackConfig& config,
                                             const KnownCompensation& truth, double first_deg,
                                             double last_deg, double step_deg,
                                             double range_noise_m = 0.0,
                                             double azimuth_deg = 40.0) {
  const auto compensation =
      geometry::ElevationCompensation::create(truth.breakpoints_deg, truth.slopes);
  std::mt19937 random(12345);
  std::normal_distribution<double> noise(0.0, range_noise_m > 0.0 ? range_noise_m : 1.0);
  std::vector<TestShot> shots;
  int line = 1;
  for (double sight_deg = first_deg; sight_deg <= last_deg + 1e-9; sight_deg += step_deg) {
    const double command_deg = sight_deg + compensation->compensation_deg(sight_deg);
    double range_m = config.robot.height_m * std::tan(radians(sight_deg));
    if (range_noise_m > 0.0) range_m += noise(random);
    TestShot shot;
    shot.line = line++;
    shot.theta1_deg = azimuth_deg - config.robot.joint1_zero_offset_deg;
    shot.theta2_deg = command_deg - config.robot.joint2_zero_offset_deg;
    shot.landing_m =
        range_m * Eigen::Vector2d(std::cos(radians(azimuth_deg)), std::sin(radians(azimuth_deg)));
    shot.range_m = range_m;
    shots.push_back(shot);
  }
  return shots;
}

}  // namespace firetrack::app::calibration::shots_testing
