// config/sim.toml's elevation compensation (eq 9) is what a commissioning
// engineer would fit from test shots of the simulator's default jet: the
// slopes come out of the least-squares fit again, and aiming with them puts
// the first shot close to the fire across the monitoring area.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "firetrack/app/config/config.hpp"
#include "firetrack/app/wiring/geometry_model.hpp"
#include "firetrack/geometry/compensation.hpp"
#include "firetrack/geometry/compensation_breakpoints.hpp"
#include "firetrack/sim/scenario.hpp"

namespace firetrack {
namespace {

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

// The jet the simulator flies when a scenario says nothing about water.
geometry::JetParameters default_sim_jet() {
  const sim::ScenarioWater water;
  geometry::JetParameters jet;
  jet.pressure_mpa = water.pressure_mpa;
  jet.nozzle_velocity_coefficient = water.nozzle_velocity_coefficient;
  jet.drag_per_m = water.drag_per_m;
  return jet;
}

// Test shots as on site: joint 2 stepped through its useful range, the
// range of each landing measured.
std::vector<geometry::CompensationShot> test_shots(const geometry::RobotKinematics& kinematics,
                                                   const geometry::JetBallistics& jet) {
  std::vector<geometry::CompensationShot> shots;
  std::vector<Eigen::Vector3d> points;
  for (double theta2 = 5.0; theta2 <= 95.0; theta2 += 1.0) {
    const geometry::JointAngles command{45.0, theta2};
    const auto landing = jet.trajectory(command, 0.01, points);
    if (!landing) continue;
    shots.push_back({kinematics.geometric_from_joint(command).theta2_deg, landing->range_m()});
  }
  return shots;
}

TEST(SimCompensation, SimTomlSlopesAreTheFitToTheSimulatorsDefaultJet) {
  const app::FiretrackConfig config = app::load_config(kSource / "config" / "sim.toml");
  const app::GeometryModel model(config);
  const geometry::JetBallistics sim_jet(model.kinematics, default_sim_jet());
  const auto shots = test_shots(model.kinematics, sim_jet);
  ASSERT_GT(shots.size(), 40u);
  const auto fit = geometry::fit_compensation_slopes(shots, config.robot.height_m,
                                                     config.compensation_breakpoints_deg);
  ASSERT_TRUE(fit.has_value()) << geometry::name(fit.error().kind);
  ASSERT_EQ(fit->slopes.size(), config.compensation_slopes.size());
  for (std::size_t i = 0; i < fit->slopes.size(); ++i) {
    EXPECT_NEAR(config.compensation_slopes[i], fit->slopes[i], 0.002)
        << "slope " << i << ": sim.toml has " << config.compensation_slopes[i] << ", the fit "
        << fit->slopes[i];
  }
}

// Freeing the breakpoints on the same shots: the real jet bends where the
// paper's breakpoints do not say, and the fit finds a closer curve.
TEST(SimCompensation, FittedBreakpointsFollowTheSimulatorsJetCloser) {
  const app::FiretrackConfig config = app::load_config(kSource / "config" / "sim.toml");
  const app::GeometryModel model(config);
  const geometry::JetBallistics sim_jet(model.kinematics, default_sim_jet());
  const auto shots = test_shots(model.kinematics, sim_jet);
  const std::vector<double>& start = config.compensation_breakpoints_deg;
  std::vector<std::size_t> free;
  for (std::size_t i = 1; i + 1 < start.size(); ++i) free.push_back(i);
  const auto fit = geometry::fit_compensation_breakpoints(shots, config.robot.height_m, start,
                                                          {.free_indices = free});
  ASSERT_TRUE(fit.has_value()) << geometry::name(fit.error().kind);
  std::printf("model jet: rms %.3f deg at the configured breakpoints, %.3f deg fitted at",
              fit->start_rms_residual_deg, fit->fit.rms_residual_deg);
  for (const double breakpoint : fit->breakpoints_deg) std::printf(" %.2f", breakpoint);
  std::printf("\n");
  // Measured 0.464 against 0.285 degrees: a real gain, not a rounding.
  EXPECT_LT(fit->fit.rms_residual_deg, 0.75 * fit->start_rms_residual_deg);
  for (std::size_t i = 1; i < fit->breakpoints_deg.size(); ++i) {
    EXPECT_GE(fit->breakpoints_deg[i] - fit->breakpoints_deg[i - 1], 2.0 - 1e-9) << i;
  }
  EXPECT_EQ(fit->breakpoints_deg.front(), start.front());
  EXPECT_EQ(fit->breakpoints_deg.back(), start.back());
}

TEST(SimCompensation, TheFirstShotLandsNearTheFireAcrossTheArea) {
  const app::FiretrackConfig config = app::load_config(kSource / "config" / "sim.toml");
  const app::GeometryModel model(config);
  const geometry::JetBallistics sim_jet(model.kinematics, default_sim_jet());
  std::vector<Eigen::Vector3d> points;
  double worst_m = 0.0;
  for (double range_m = 5.0; range_m <= config.limits.monitoring_radius_m; range_m += 2.5) {
    const Eigen::Vector2d fire_m = range_m * Eigen::Vector2d(std::cos(0.6), std::sin(0.6));
    const geometry::AimSolution aim = model.aim_solver.aim(fire_m);
    ASSERT_TRUE(aim.reachable()) << range_m;
    const auto landing = sim_jet.trajectory(aim.command, 0.01, points);
    ASSERT_TRUE(landing.has_value()) << range_m;
    const double error_m = (landing->ground_m - fire_m).norm();
    worst_m = std::max(worst_m, error_m);
    // Within the splash radius the simulator draws (0.4 m + 2% of the
    // range), so that the first shot already wets the fire.
    EXPECT_LE(error_m, 0.4 + 0.02 * range_m) << "fire at " << range_m << " m";
  }
  RecordProperty("worst_first_shot_error_m", std::to_string(worst_m));
}

}  // namespace
}  // namespace firetrack
