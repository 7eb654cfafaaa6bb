// Temporal confirmation, on hand-made detections: N of M frames at a
// consistent position, flicker, stable ids, and never a single frame.

#include "firetrack/vision/flame_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace firetrack::vision {
namespace {

const cv::Size kFrame{1280, 720};

FlameCandidate candidate_at(double u, double v, double area = 400.0, double brightness = 220.0) {
  FlameCandidate candidate;
  candidate.bottom_px = {u, v};
  candidate.centroid_px = {u, v - 10.0};
  candidate.area_px = area;
  candidate.mean_intensity = brightness;
  candidate.radiant_sum = area * brightness;
  candidate.peak_intensity = 250.0;
  return candidate;
}

FlameDetection detection_of(std::initializer_list<FlameCandidate> candidates) {
  FlameDetection detection;
  detection.verdict = FrameVerdict::usable;
  detection.candidates = candidates;
  return detection;
}

// A flame's area swings by about 10% from frame to frame.
double flickering_area(int frame) { return 400.0 * (1.0 + 0.1 * std::sin(1.7 * frame)); }

TEST(FlameTracker, ConfirmsAfterNOfMFramesNotBefore) {
  FlameTracker tracker;  // 5 of 7
  for (int frame = 0; frame < 4; ++frame) {
    tracker.update(detection_of({candidate_at(600, 400, flickering_area(frame))}), kFrame);
    ASSERT_EQ(tracker.flames().size(), 1u);
    EXPECT_FALSE(tracker.flames()[0].confirmed) << "frame " << frame;
  }
  tracker.update(detection_of({candidate_at(600, 400, flickering_area(4))}), kFrame);
  EXPECT_TRUE(tracker.flames()[0].confirmed);
  EXPECT_EQ(tracker.flames()[0].hits_in_window, 5);
}

TEST(FlameTracker, ToleratesMissedFramesWithinTheWindow) {
  FlameTracker tracker;
  // Seen, missed, seen ... : 5 hits within 7 frames.
  const bool seen[] = {true, true, false, true, false, true, true};
  for (int frame = 0; frame < 7; ++frame) {
    tracker.update(seen[frame] ? detection_of({candidate_at(600, 400, flickering_area(frame))})
                               : detection_of({}),
                   kFrame);
  }
  ASSERT_EQ(tracker.flames().size(), 1u);
  EXPECT_TRUE(tracker.flames()[0].confirmed);
}

TEST(FlameTracker, SingleFrameGlintNeverConfirms) {
  FlameTracker tracker;
  for (int frame = 0; frame < 200; ++frame) {
    // A glint somewhere new every frame.
    const double u = 50.0 + (frame * 173) % 1100;
    const double v = 60.0 + (frame * 97) % 600;
    tracker.update(detection_of({candidate_at(u, v, flickering_area(frame))}), kFrame);
    EXPECT_FALSE(tracker.any_confirmed()) << "frame " << frame;
  }
}

TEST(FlameTracker, ParametersThatLetOneFrameConfirmAreRefused) {
  FlameTrackerParams params;
  params.confirm_hits = 1;
  EXPECT_THROW(FlameTracker{params}, std::invalid_argument);
  params.confirm_hits = 8;
  params.window_frames = 7;
  EXPECT_FALSE(validate(params).empty());
}

TEST(FlameTracker, SteadyHotObjectFailsTheFlickerCue) {
  FlameTracker tracker;
  for (int frame = 0; frame < 30; ++frame) {
    tracker.update(detection_of({candidate_at(600, 400, 400.0, 220.0)}), kFrame);
  }
  ASSERT_EQ(tracker.flames().size(), 1u);
  EXPECT_EQ(tracker.flames()[0].hits_in_window, 7);
  EXPECT_FALSE(tracker.flames()[0].confirmed);

  FlameTrackerParams without_flicker;
  without_flicker.require_flicker = false;
  FlameTracker lenient(without_flicker);
  for (int frame = 0; frame < 7; ++frame)
    lenient.update(detection_of({candidate_at(600, 400)}), kFrame);
  EXPECT_TRUE(lenient.any_confirmed());
}

TEST(FlameTracker, WanderingBlobIsNotAConsistentPosition) {
  FlameTracker tracker;
  // Moves 8 px a frame: always within the match gate (3% of the diagonal,
  // 44 px) but drifting beyond the position tolerance (1.5%, 22 px).
  for (int frame = 0; frame < 20; ++frame) {
    tracker.update(detection_of({candidate_at(300 + 8.0 * frame, 400, flickering_area(frame))}),
                   kFrame);
  }
  ASSERT_EQ(tracker.flames().size(), 1u);
  EXPECT_FALSE(tracker.flames()[0].confirmed);
}

TEST(FlameTracker, TracksSeveralFlamesWithStableIds) {
  FlameTracker tracker;
  std::uint32_t left_id = 0;
  std::uint32_t right_id = 0;
  for (int frame = 0; frame < 12; ++frame) {
    // Order of detections alternates: ids must follow positions, not order.
    const FlameCandidate left = candidate_at(300 + (frame % 2), 500, flickering_area(frame));
    const FlameCandidate right = candidate_at(900, 450 - (frame % 3), flickering_area(frame + 3));
    tracker.update(frame % 2 == 0 ? detection_of({left, right}) : detection_of({right, left}),
                   kFrame);
    ASSERT_EQ(tracker.flames().size(), 2u);
    for (const TrackedFlame& flame : tracker.flames()) {
      std::uint32_t& id = flame.latest.bottom_px.x < 600 ? left_id : right_id;
      if (id == 0) id = flame.id;
      EXPECT_EQ(flame.id, id) << "frame " << frame;
    }
  }
  EXPECT_NE(left_id, right_id);
  EXPECT_TRUE(tracker.flames()[0].confirmed);
  EXPECT_TRUE(tracker.flames()[1].confirmed);
}

TEST(FlameTracker, FlameGoneForAWholeWindowIsDropped) {
  FlameTracker tracker;
  for (int frame = 0; frame < 7; ++frame) {
    tracker.update(detection_of({candidate_at(600, 400, flickering_area(frame))}), kFrame);
  }
  ASSERT_TRUE(tracker.any_confirmed());
  const std::uint32_t first_id = tracker.flames()[0].id;
  for (int frame = 0; frame < 6; ++frame) tracker.update(detection_of({}), kFrame);
  ASSERT_EQ(tracker.flames().size(), 1u);
  EXPECT_FALSE(tracker.flames()[0].confirmed);  // 1 hit left in the window
  tracker.update(detection_of({}), kFrame);
  EXPECT_TRUE(tracker.flames().empty());
  // A flame there again later is a new track.
  tracker.update(detection_of({candidate_at(600, 400)}), kFrame);
  ASSERT_EQ(tracker.flames().size(), 1u);
  EXPECT_NE(tracker.flames()[0].id, first_id);
}

}  // namespace
}  // namespace firetrack::vision
