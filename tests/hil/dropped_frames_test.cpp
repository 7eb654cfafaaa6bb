// Frames the camera loses (the scenario's [camera] drop_probability and
// drop_burst_frames) reach the controller as gaps in the frames' sequence
// numbers and stamps, as from V4L2. The controller copes: a cycle without a
// frame hands no frame on (never the last one again), a gap within
// [control.faults] camera_stall_s is no fault and the fire is still put out,
// and a gap beyond it, seen by a cycle without a frame, is the camera stall
// it is.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <optional>

#include "firetrack/app/config/config.hpp"
#include "firetrack/control/controller.hpp"
#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/sim_world.hpp"
#include "sim_bench.hpp"

namespace firetrack::hil {
namespace {

using control::SupervisorState;
using control::TransitionReason;

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

sim::Scenario losing(double probability, double burst_frames) {
  sim::Scenario scenario = sim::load_scenario(kSource / "scenarios" / "paper_25_25.toml");
  scenario.camera.drop_probability = probability;
  scenario.camera.drop_burst_frames = burst_frames;
  return scenario;
}

// What the controller was handed, cycle by cycle.
struct Handed {
  std::optional<std::uint64_t> last_sequence;
  std::optional<double> last_frame_s;
  std::uint64_t frames = 0;
  std::uint64_t cycles_without = 0;
  std::uint64_t gaps = 0;          // frames lost between two handed on
  std::uint64_t longest_step = 0;  // in sequence numbers
  bool repeated = false;           // a frame handed on twice, or out of order

  void see(const control::Controller& controller, double now_s) {
    const hal::Frame* frame = controller.last_frame();
    if (frame == nullptr) {
      ++cycles_without;
      return;
    }
    ++frames;
    if (last_sequence) {
      if (frame->sequence <= *last_sequence) repeated = true;
      const std::uint64_t step = frame->sequence - *last_sequence;
      if (step > 1) ++gaps;
      longest_step = std::max(longest_step, step);
    }
    last_sequence = frame->sequence;
    last_frame_s = now_s;
  }
};

bool all_out(const sim::SimWorld& world) {
  for (const sim::FireTruth& fire : world.fires()) {
    if (fire.burning) return false;
  }
  return !world.fires().empty();
}

TEST(HilDroppedFrames, SingleLostFramesAreNoFaultAndTheFireIsStillPutOut) {
  // One frame in seven lost, never two in a row: gaps of 80 ms at 25
  // frames/s, within camera_stall_s (0.1 s).
  SimBench bench(app::load_config(kSource / "config" / "sim.toml"), losing(0.15, 1.0));
  Handed handed;
  bool faulted = false;
  const bool out =
      bench.step_until([&] { return all_out(bench.world()); }, 120.0,
                       [&] {
                         handed.see(bench.controller(), bench.world().now_s());
                         faulted = faulted || bench.controller().state() == SupervisorState::fault;
                       });
  EXPECT_TRUE(out) << "the fire still burns";
  EXPECT_FALSE(faulted);
  EXPECT_FALSE(handed.repeated) << "a frame was handed on twice";
  // The losses came all through the incident, whatever its length: about
  // one frame in seven, so more than one gap per ten frames handed on.
  EXPECT_GT(handed.frames, 100u);
  EXPECT_GT(10 * handed.gaps, handed.frames);
  EXPECT_EQ(handed.longest_step, 2u);
  EXPECT_GT(handed.cycles_without, 0u);
  // Every frame the controller counted was one the camera delivered.
  EXPECT_EQ(bench.controller().status().frames, handed.frames);
  std::printf("lost frames: %llu gaps over %llu frames, %llu cycles without a frame\n",
              static_cast<unsigned long long>(handed.gaps),
              static_cast<unsigned long long>(handed.frames),
              static_cast<unsigned long long>(handed.cycles_without));
}

TEST(HilDroppedFrames, AGapBeyondTheCameraTimeoutIsACameraStall) {
  // Runs of four on average: the first run of two or more is a gap of at
  // least 120 ms.
  const app::FiretrackConfig config = app::load_config(kSource / "config" / "sim.toml");
  const double timeout_s = config.control.faults.camera_stall_s;
  SimBench bench(config, losing(0.05, 4.0));
  Handed handed;
  std::optional<double> gap_at_fault_s;
  std::uint64_t longest_step_before = 0;
  const bool faulted = bench.step_until(
      [&] { return bench.controller().state() == SupervisorState::fault; }, 60.0,
      [&] {
        handed.see(bench.controller(), bench.world().now_s());
        if (bench.controller().state() == SupervisorState::fault) {
          gap_at_fault_s = bench.world().now_s() - handed.last_frame_s.value_or(0.0);
        } else {
          longest_step_before = handed.longest_step;
        }
      });
  ASSERT_TRUE(faulted);
  EXPECT_EQ(bench.controller().transitions().back().reason, TransitionReason::camera_stall);
  ASSERT_TRUE(gap_at_fault_s);
  EXPECT_GT(*gap_at_fault_s, timeout_s);
  // The check runs at the cycles, which wait 1.5 periods for a frame: two
  // frames lost (120 ms) end in the cycle that would have seen the gap, so
  // the first stall is a run of three or more (160 ms).
  EXPECT_LE(longest_step_before, 3u);
  EXPECT_FALSE(handed.repeated);
}

}  // namespace
}  // namespace firetrack::hil
