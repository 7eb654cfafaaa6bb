// Learning the jet (docs/aim-map.md): the fit over the pairs kept, the range
// table of a fitted jet, and one settled landing's whole learning as the
// control thread does it, with the fit's maximum of pairs kept.

#include <benchmark/benchmark.h>

#include <vector>

#include "firetrack/control/jet_learning.hpp"
#include "firetrack/geometry/jet_fit.hpp"

namespace {

using firetrack::geometry::JetBallistics;
using firetrack::geometry::JetParameters;
using firetrack::geometry::JetShot;
using firetrack::geometry::RobotKinematics;

RobotKinematics kinematics() {
  firetrack::geometry::RobotGeometry robot;
  robot.height_m = 25.0;
  robot.link_m = 0.6;
  return RobotKinematics(robot);
}

JetParameters configured() {
  JetParameters jet;
  jet.pressure_mpa = 0.8;
  jet.nozzle_velocity_coefficient = 0.97;
  jet.drag_per_m = 0.012;
  return jet;
}

// Pairs of a jet with twice the drag and 0.9 of the speed, joint 2 from 50
// to 95 degrees.
std::vector<JetShot> pairs(std::size_t count) {
  const JetBallistics real(kinematics(), firetrack::geometry::with_fit(configured(), 0.024, 0.9));
  std::vector<JetShot> shots;
  for (std::size_t i = 0; i < count; ++i) {
    const double theta2_deg =
        50.0 + 45.0 * static_cast<double>(i) / std::max<double>(1.0, count - 1.0);
    const firetrack::geometry::JointAngles command{45.0, theta2_deg};
    shots.push_back({command, real.landing(command)->ground_m});
  }
  return shots;
}

void BM_JetFit(benchmark::State& state) {
  const std::vector<JetShot> shots = pairs(static_cast<std::size_t>(state.range(0)));
  const RobotKinematics robot = kinematics();
  int iterations = 0;
  for (auto _ : state) {
    auto fit = firetrack::geometry::fit_jet(robot, configured(), shots, {});
    iterations = fit ? fit->iterations : -1;
    benchmark::DoNotOptimize(fit);
  }
  state.counters["iterations"] = iterations;
}

void BM_JetRangeTable(benchmark::State& state) {
  const JetBallistics jet(kinematics(), configured());
  for (auto _ : state) {
    firetrack::geometry::JetRangeTable table(jet, 0.0, 120.0);
    benchmark::DoNotOptimize(table);
  }
}

// One more settled landing with the default maximum (24) kept: the copy
// the aim map's re-basing needs, the plausibility check, the fit (from the
// previous one) and the table.
void BM_JetLearningOneMorePair(benchmark::State& state) {
  const JetBallistics model(kinematics(), configured());
  firetrack::geometry::AimLimits limits;
  limits.monitoring_radius_m = 65.0;
  firetrack::control::JetLearning learning({}, model, limits);
  const std::vector<JetShot> shots = pairs(25);
  learning.restore({shots.begin(), shots.begin() + 24});
  for (auto _ : state) {
    const firetrack::control::JetLearning before = learning;
    const bool changed = learning.learn(shots.back().command, shots.back().landing_m);
    benchmark::DoNotOptimize(changed);
    benchmark::DoNotOptimize(before);
  }
}

}  // namespace

BENCHMARK(BM_JetFit)->Arg(1)->Arg(5)->Arg(24)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JetRangeTable)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JetLearningOneMorePair)->Unit(benchmark::kMillisecond);
