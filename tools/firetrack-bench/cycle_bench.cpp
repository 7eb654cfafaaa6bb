// One full control cycle, frame in to command out, at 1280 x 720 on one
// core: the budget is a median of at most 5 ms and a p99 of at most
// twice the median. The cycles are those of a whole simulated incident (the
// paper's (25, 25) fire: idle, scan, locate, compensate, spray_track, soak,
// verify), each timed from the frame's arrival to the outputs written, so
// the simulator's rendering is not counted. Timed in the thread's CPU time:
// on these shared machines a wall-clock cycle also counts the time the
// thread was not running at all (the wall-clock figures, the controller's
// own last_cycle_ms, are reported beside). The baseline, on each cycle's
// frame right after it, is one plain pass over the frame (a sum of every
// pixel): the ratio says how many such passes a cycle costs.

#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "firetrack/app/config/config.hpp"
#include "firetrack/app/wiring/device_factory.hpp"
#include "firetrack/app/wiring/geometry_model.hpp"
#include "firetrack/common/statistics.hpp"
#include "firetrack/control/controller.hpp"
#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/sim_world.hpp"

namespace {

using namespace firetrack;

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

double thread_cpu_ms() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) * 1e3 + static_cast<double>(now.tv_nsec) * 1e-6;
}

// config/sim.toml's camera at twice the resolution: the same field of view.
app::FiretrackConfig config_720p() {
  app::FiretrackConfig config = app::load_config(kSource / "config" / "sim.toml");
  config.camera.width_px = 1280;
  config.camera.height_px = 720;
  config.camera.fx_px *= 2.0;
  config.camera.fy_px *= 2.0;
  config.camera.cx_px = 639.5;
  config.camera.cy_px = 359.5;
  return config;
}

sim::Scenario scenario_720p() {
  sim::Scenario scenario = sim::load_scenario(kSource / "scenarios" / "paper_25_25.toml");
  scenario.camera.width = 1280;
  scenario.camera.height = 720;
  return scenario;
}

// The controller on the simulated world, started again when the
// scenario's time is up.
class IncidentCycles {
 public:
  IncidentCycles() : config_(config_720p()), scenario_(scenario_720p()), model_(config_) {
    restart();
  }

  // One cycle; false where the camera delivered no frame.
  bool step() {
    if (world_->now_s() >= scenario_.duration_s) restart();
    controller_->step();
    return controller_->last_frame() != nullptr;
  }
  // The controller's own figure: the thread's CPU time from the frame's
  // hand-over to the outputs written, so the world's rendering is not in it.
  double cycle_cpu_ms() const { return controller_->status().last_cycle_cpu_ms; }
  const control::Controller& controller() const { return *controller_; }
  double frame_period_ms() const { return 1000.0 / config_.control.frame_rate_hz; }

 private:
  void restart() {
    controller_.reset();
    world_ =
        std::make_unique<sim::SimWorld>(scenario_, config_.robot, app::sim_wiring(config_.control));
    controller_ = std::make_unique<control::Controller>(
        config_.control, control::ControlModel{model_.localiser, model_.aim_solver, model_.jet},
        world_->devices());
  }

  app::FiretrackConfig config_;
  sim::Scenario scenario_;
  app::GeometryModel model_;
  std::unique_ptr<sim::SimWorld> world_;
  std::unique_ptr<control::Controller> controller_;
};

// 0 for no cycles, as the counters have no "none".
double percentile_or_zero(const std::vector<double>& values, double share) {
  return percentile(values, share).value_or(0.0);
}

void BM_ControlCycle1280x720(benchmark::State& state) {
  IncidentCycles cycles;
  std::vector<double> cycle_ms;
  std::vector<double> wall_ms;
  std::vector<double> baseline_ms;
  cycle_ms.reserve(static_cast<std::size_t>(state.max_iterations));
  wall_ms.reserve(static_cast<std::size_t>(state.max_iterations));
  baseline_ms.reserve(static_cast<std::size_t>(state.max_iterations));
  for (auto _ : state) {
    while (!cycles.step()) {
    }
    const double ms = cycles.cycle_cpu_ms();
    state.SetIterationTime(ms / 1000.0);
    cycle_ms.push_back(ms);
    wall_ms.push_back(cycles.controller().status().last_cycle_ms);
    // The baseline on the very frame the cycle had.
    const hal::Frame& frame = *cycles.controller().last_frame();
    const cv::Mat pixels(frame.height_px, frame.width_px,
                         frame.format == hal::PixelFormat::grey8 ? CV_8UC1 : CV_8UC3,
                         const_cast<std::uint8_t*>(frame.data),
                         static_cast<std::size_t>(frame.stride_bytes));
    const double started_ms = thread_cpu_ms();
    benchmark::DoNotOptimize(cv::sum(pixels));
    baseline_ms.push_back(thread_cpu_ms() - started_ms);
  }
  const double p50 = percentile_or_zero(cycle_ms, 0.5);
  const double p99 = percentile_or_zero(cycle_ms, 0.99);
  const double baseline_p50 = percentile_or_zero(baseline_ms, 0.5);
  state.counters["cycle_p50_ms"] = p50;
  state.counters["cycle_p99_ms"] = p99;
  state.counters["cycle_max_ms"] = *std::max_element(cycle_ms.begin(), cycle_ms.end());
  state.counters["p99_over_p50"] = p50 > 0.0 ? p99 / p50 : 0.0;
  state.counters["wall_p50_ms"] = percentile_or_zero(wall_ms, 0.5);
  state.counters["wall_p99_ms"] = percentile_or_zero(wall_ms, 0.99);
  state.counters["baseline_pass_p50_ms"] = baseline_p50;
  state.counters["cycle_over_baseline"] = baseline_p50 > 0.0 ? p50 / baseline_p50 : 0.0;
  // Cycles whose own work took longer than a frame: each would drop the
  // next frame on the robot's dedicated core (CI's budget check,
  // tests/bench, reads these with the p99 against the frame period).
  const double frame_period_ms = cycles.frame_period_ms();
  state.counters["frame_period_ms"] = frame_period_ms;
  state.counters["overruns"] = static_cast<double>(std::count_if(
      cycle_ms.begin(), cycle_ms.end(), [&](double ms) { return ms > frame_period_ms; }));
}

}  // namespace

// 3000 cycles: 120 s of the incident at 25 frames a second, every state.
BENCHMARK(BM_ControlCycle1280x720)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3000)
    ->Repetitions(3);
