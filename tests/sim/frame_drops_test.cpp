// Frames the simulated camera exposes but never delivers: lost in runs at
// the scenario's share and mean run length, and the frames that do arrive
// carry the gap in their sequence numbers and stamps, as from V4L2.

#include "frame_drops.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/sim_world.hpp"
#include "sim_test_world.hpp"

namespace firetrack::sim {
namespace {

TEST(FrameDrops, LosesTheScenariosShareInRunsOfItsMeanLength) {
  FrameDrops drops(0.2, 3.0, 7);
  constexpr int kFrames = 200000;
  int lost = 0;
  int runs = 0;
  bool previous = false;
  for (int i = 0; i < kFrames; ++i) {
    const bool now = drops.next_lost();
    lost += now ? 1 : 0;
    if (now && !previous) ++runs;
    previous = now;
  }
  EXPECT_NEAR(static_cast<double>(lost) / kFrames, 0.2, 0.01);
  ASSERT_GT(runs, 0);
  EXPECT_NEAR(static_cast<double>(lost) / runs, 3.0, 0.15);
}

TEST(FrameDrops, RunsOfOneNeverLoseTwoFramesTogetherAndNoneLosesNothing) {
  FrameDrops single(0.3, 1.0, 3);
  bool previous = false;
  int lost = 0;
  for (int i = 0; i < 10000; ++i) {
    const bool now = single.next_lost();
    EXPECT_FALSE(now && previous) << "frame " << i;
    lost += now ? 1 : 0;
    previous = now;
  }
  EXPECT_NEAR(lost / 10000.0, 0.3, 0.02);
  FrameDrops none(0.0, 5.0, 3);
  for (int i = 0; i < 1000; ++i) ASSERT_FALSE(none.next_lost());
}

struct Delivered {
  std::uint64_t sequence;
  double stamp_s;
};

std::vector<Delivered> deliver(const Scenario& scenario, int frames) {
  SimWorld world(scenario, sim_test::roof_robot(), SimWiring{});
  std::vector<Delivered> out;
  hal::Frame frame;
  while (static_cast<int>(out.size()) < frames) {
    // The controller's own wait: one and a half periods.
    const hal::CameraResult result =
        world.devices().camera.wait_for_frame(hal::from_seconds(0.06), frame);
    if (result == hal::CameraResult::frame) {
      out.push_back({frame.sequence, hal::seconds(frame.captured.time_since_epoch())});
    }
  }
  return out;
}

TEST(SimCamera, LostFramesReachTheControllerAsGapsInSequenceAndStamp) {
  Scenario scenario;
  scenario.camera.drop_probability = 0.25;
  scenario.camera.drop_burst_frames = 2.0;
  const std::vector<Delivered> frames = deliver(scenario, 600);
  const double period_s = 1.0 / scenario.camera.fps;
  const double jitter_s = scenario.camera.timestamp_jitter_ms / 1000.0;
  std::uint64_t missing = 0;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    ASSERT_GT(frames[i].sequence, frames[i - 1].sequence);
    const std::uint64_t step = frames[i].sequence - frames[i - 1].sequence;
    missing += step - 1;
    // The stamp moves on by the frames exposed since, lost ones too.
    EXPECT_NEAR(frames[i].stamp_s - frames[i - 1].stamp_s, static_cast<double>(step) * period_s,
                2.0 * jitter_s + 1e-6);
  }
  const double lost_share = static_cast<double>(missing) /
                            static_cast<double>(frames.back().sequence - frames[0].sequence);
  EXPECT_NEAR(lost_share, 0.25, 0.06);
  // The same seed loses the same frames.
  const std::vector<Delivered> again = deliver(scenario, 600);
  for (std::size_t i = 0; i < frames.size(); ++i) ASSERT_EQ(again[i].sequence, frames[i].sequence);
}

TEST(SimCamera, ByDefaultNoFrameIsLost) {
  const std::vector<Delivered> frames = deliver(Scenario{}, 200);
  for (std::size_t i = 0; i < frames.size(); ++i) ASSERT_EQ(frames[i].sequence, i);
}

}  // namespace
}  // namespace firetrack::sim
