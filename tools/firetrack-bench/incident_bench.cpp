// A whole simulated incident, one core: the paper's (35, 35) scenario, 120 s
// of simulated time at 640 x 360, through the real controller. The issue's
// budget is 20 s of wall time. The baseline is the same 120 s of the world
// alone, its IR filter in (as during a scan, most of an incident), rendering
// and delivering every frame and stepping the devices and the water with no
// controller: the ratio shows what the control code and its visible frames
// add to the world's own cost.

#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>

#include "firetrack/app/config/config.hpp"
#include "firetrack/hal/camera.hpp"
#include "firetrack/hal/filter_switch.hpp"
#include "firetrack/harness/sim_incident.hpp"
#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/sim_world.hpp"

namespace {

using namespace firetrack;

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

struct IncidentInputs {
  app::FiretrackConfig config = app::load_config(kSource / "config" / "sim.toml");
  sim::Scenario scenario = sim::load_scenario(kSource / "scenarios" / "paper_35_35.toml");
};

void BM_SimIncident120s(benchmark::State& state) {
  const IncidentInputs inputs;
  for (auto _ : state) {
    const harness::IncidentReport report = harness::run_incident(inputs.config, inputs.scenario);
    benchmark::DoNotOptimize(report.frames);
    state.counters["frames"] = static_cast<double>(report.frames);
  }
}

void BM_SimIncidentBaselineWorldOnly120s(benchmark::State& state) {
  const IncidentInputs inputs;
  for (auto _ : state) {
    sim::SimWorld world(inputs.scenario, inputs.config.robot, sim::SimWiring{});
    world.devices().filter.request(hal::FilterPosition::ir_in);
    hal::Frame frame;
    std::uint64_t frames = 0;
    while (world.now_s() < inputs.scenario.duration_s) {
      if (world.devices().camera.wait_for_frame(std::chrono::milliseconds(60), frame) ==
          hal::CameraResult::frame) {
        ++frames;
      }
    }
    benchmark::DoNotOptimize(frames);
    state.counters["frames"] = static_cast<double>(frames);
  }
}

}  // namespace

// Seconds per incident: three repetitions of one incident each keep the
// whole run near a minute.
BENCHMARK(BM_SimIncidentBaselineWorldOnly120s)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK(BM_SimIncident120s)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);
