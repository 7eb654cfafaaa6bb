// An area fire wider than the splash (issue 17): the world's fire goes out
// part by part where each part gets its dose, so the controller must wet
// all of it ([control.sweep], docs/algorithms.md). Judged by the world's
// truth only: whether its fire cells still burn, and where its water fell.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "firetrack/app/config/config.hpp"
#include "firetrack/harness/sim_incident.hpp"
#include "firetrack/sim/scenario.hpp"
#include "sim_bench.hpp"

namespace firetrack::app {
namespace {

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

FiretrackConfig sim_config() { return load_config(kSource / "config" / "sim.toml"); }

// A 2.4 m pool fire 28 m out, on the default world (its own water, wind
// and supply): at that range the world's splash is about 1.9 m across, so
// a splash held on the centre leaves a rim dry, and the fire grows.
constexpr double kFireX = 20.0;
constexpr double kFireY = 20.0;
constexpr double kFireDiameterM = 2.4;
constexpr double kDurationS = 240.0;

sim::Scenario area_fire() {
  return sim::parse_scenario("duration_s = " + std::to_string(kDurationS) +
                                 "\n[alarm]\nat_s = 1.0\n[[fire]]\nx_m = " +
                                 std::to_string(kFireX) + "\ny_m = " + std::to_string(kFireY) +
                                 "\ndiameter_m = " + std::to_string(kFireDiameterM) + "\n",
                             "area_fire_test");
}

// Points over the fire's area at ignition, every 0.25 m, and for how long
// the world's splash covered each.
struct WettedPoints {
  std::vector<Eigen::Vector2d> points_m;
  std::vector<double> wetted_s;

  WettedPoints() {
    const Eigen::Vector2d centre(kFireX, kFireY);
    const double radius_m = 0.5 * kFireDiameterM;
    for (double x = -radius_m; x <= radius_m; x += 0.25) {
      for (double y = -radius_m; y <= radius_m; y += 0.25) {
        if (std::hypot(x, y) <= radius_m) points_m.push_back(centre + Eigen::Vector2d(x, y));
      }
    }
    wetted_s.assign(points_m.size(), 0.0);
  }
  void see(const sim::WaterTruth& water, double dt_s) {
    if (!water.landing) return;
    for (std::size_t i = 0; i < points_m.size(); ++i) {
      if ((points_m[i] - water.landing_m).norm() <= water.splash_radius_m) wetted_s[i] += dt_s;
    }
  }
  double least_s() const { return *std::min_element(wetted_s.begin(), wetted_s.end()); }
};

struct AreaRun {
  bool burning = true;
  std::optional<double> out_at_s;
  double out_fraction = 0.0;
  double least_wetted_s = 0.0;  // the least any point of the fire had the splash on it
  int fire_out_transitions = 0;
};

AreaRun run(FiretrackConfig config) {
  hil::SimBench bench(std::move(config), area_fire());
  WettedPoints wetted;
  double previous_s = bench.world().now_s();
  bench.step_until([] { return false; }, kDurationS,
                   [&] {
                     wetted.see(bench.world().water(), bench.world().now_s() - previous_s);
                     previous_s = bench.world().now_s();
                   });
  AreaRun result;
  const sim::FireTruth& fire = bench.world().fires().at(0);
  result.burning = fire.burning;
  result.out_at_s = fire.out_at_s;
  result.out_fraction = fire.out_fraction;
  result.least_wetted_s = wetted.least_s();
  const auto& transitions = bench.controller().transitions();
  for (std::size_t i = transitions.first(); i < transitions.size(); ++i) {
    if (transitions[i].reason == control::TransitionReason::fire_out) ++result.fire_out_transitions;
  }
  std::printf("sweep %s: %s, out share %.2f, the least wetted part %.1f s under the splash\n",
              bench.config().control.sweep.enabled ? "on" : "off",
              result.burning    ? "still burning"
              : result.out_at_s ? ("out at " + std::to_string(*result.out_at_s) + " s").c_str()
                                : "out",
              result.out_fraction, result.least_wetted_s);
  return result;
}

TEST(HilAreaFire, TheSweepWetsTheWholeFireAndPutsItOut) {
  const AreaRun swept = run(sim_config());
  EXPECT_FALSE(swept.burning) << "the world's fire still burns";
  ASSERT_TRUE(swept.out_at_s);
  EXPECT_LE(*swept.out_at_s, 150.0);
  EXPECT_DOUBLE_EQ(swept.out_fraction, 1.0) << "some of the world's fire cells still burn";
  // Every part had the water on it for several seconds: at this range the
  // world's dose (60 L/m2 at about 9 L/m2 a second under the splash) takes
  // about 7 s.
  EXPECT_GE(swept.least_wetted_s, 7.0) << "parts of the fire hardly had the water on them";
  EXPECT_GE(swept.fire_out_transitions, 1) << "the controller did not verify the fire out";
}

// The same world with the splash held on the centre: the rim gets water
// only as the splash wanders, too little and too seldom, and the fire burns
// on. What puts it out above is the sweep.
TEST(HilAreaFire, WithoutTheSweepTheRimBurnsOn) {
  FiretrackConfig config = sim_config();
  config.control.sweep.enabled = false;
  const AreaRun held = run(config);
  EXPECT_TRUE(held.burning);
  EXPECT_LT(held.out_fraction, 0.9);
}

// The harness measures a sweep's landing error as its aim's: each landing
// less the offset the pattern aimed it with, against the fire's centre. At
// the end the pattern holds the water on a point of the rim, on purpose;
// taken against the centre alone the figure would be that offset.
TEST(HilAreaFire, TheFinalLandingErrorOfASweepIsItsAimsNotItsOffset) {
  const harness::IncidentReport report = harness::run_incident(sim_config(), area_fire());
  ASSERT_EQ(report.fires.size(), 1u);
  const harness::FireReport& fire = report.fires[0];
  ASSERT_TRUE(fire.final_landing_error_m && fire.final_spray_offset_m);
  std::printf("final landing error %.2f m with the pattern's mean offset %.2f m\n",
              *fire.final_landing_error_m, *fire.final_spray_offset_m);
  EXPECT_GE(*fire.final_spray_offset_m, 0.3) << "the final window was not on the rim";
  EXPECT_LE(*fire.final_landing_error_m, 0.3);
}

}  // namespace
}  // namespace firetrack::app
