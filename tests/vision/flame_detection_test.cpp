// The flame detector and tracker on synthetic IR-filter frames with known
// truth: the figures the issue asks for.

#include <gtest/gtest.h>

#include <random>

#include "firetrack/synthetic/synthetic_frames.hpp"
#include "firetrack/vision/flame_detector.hpp"
#include "firetrack/vision/flame_tracker.hpp"

namespace firetrack::vision {
namespace {

using synthetic::Distractor;
using synthetic::DistractorKind;
using synthetic::Flame;
using synthetic::IrFrameTruth;
using synthetic::IrScene;

// The candidate whose base lies nearest `truth`, or null beyond max_px.
const FlameCandidate* nearest(const FlameDetection& detection, cv::Point2d truth, double max_px) {
  const FlameCandidate* best = nullptr;
  for (const FlameCandidate& candidate : detection.candidates) {
    const double distance = cv::norm(candidate.bottom_px - truth);
    if (distance <= max_px && (best == nullptr || distance < cv::norm(best->bottom_px - truth))) {
      best = &candidate;
    }
  }
  return best;
}

// Daylight distractors the filter leaves faint, scattered away from `avoid`.
std::vector<Distractor> daylight_distractors(std::mt19937& rng, cv::Size size,
                                             cv::Rect avoid = {}) {
  const DistractorKind kinds[] = {DistractorKind::sun_glare, DistractorKind::white_shirt,
                                  DistractorKind::car, DistractorKind::puddle};
  std::uniform_real_distribution<double> u(80.0, size.width - 80.0);
  std::uniform_real_distribution<double> v(80.0, size.height - 80.0);
  std::uniform_real_distribution<double> extent(40.0, 220.0);
  std::vector<Distractor> distractors;
  for (int index = 0; index < 5; ++index) {
    Distractor distractor{kinds[(index + rng()) % 4], {u(rng), v(rng)}, extent(rng)};
    const cv::Rect box(
        cv::Point(static_cast<int>(distractor.centre_px.x - distractor.size_px / 2),
                  static_cast<int>(distractor.centre_px.y - distractor.size_px / 2)),
        cv::Size(static_cast<int>(distractor.size_px), static_cast<int>(distractor.size_px)));
    if ((box & avoid).area() > 0) continue;
    distractors.push_back(distractor);
  }
  return distractors;
}

// A random flame at least 20 px tall, somewhere in the frame.
Flame random_flame(std::mt19937& rng, cv::Size size) {
  std::uniform_real_distribution<double> height(20.0, 140.0);
  std::uniform_real_distribution<double> aspect(0.5, 1.4);
  std::uniform_real_distribution<double> peak(185.0, 250.0);
  std::uniform_real_distribution<double> flicker(0.1, 0.5);
  Flame flame;
  flame.height_px = height(rng);
  flame.width_px = std::max(10.0, flame.height_px * aspect(rng));
  std::uniform_real_distribution<double> u(flame.width_px, size.width - flame.width_px);
  std::uniform_real_distribution<double> v(flame.height_px * 1.5 + 10.0, size.height - 10.0);
  flame.base_centre_px = {u(rng), v(rng)};
  flame.peak_intensity = peak(rng);
  flame.flicker = flicker(rng);
  return flame;
}

TEST(FlameDetection, BaseCentreWithinTwoPixelsForFlamesTwentyPixelsTall) {
  std::mt19937 rng(11);
  FlameDetector detector;
  FlameDetection detection;
  double worst_px = 0.0;
  int measured = 0;
  for (int scene_index = 0; scene_index < 60; ++scene_index) {
    IrScene scene;
    scene.flames = {random_flame(rng, scene.size)};
    scene.imaging.noise_sigma = scene_index % 3;
    const cv::Rect flame_box(
        cv::Point(
            static_cast<int>(scene.flames[0].base_centre_px.x - scene.flames[0].width_px),
            static_cast<int>(scene.flames[0].base_centre_px.y - 1.5 * scene.flames[0].height_px)),
        cv::Size(static_cast<int>(2 * scene.flames[0].width_px),
                 static_cast<int>(1.6 * scene.flames[0].height_px)));
    scene.distractors = daylight_distractors(rng, scene.size, flame_box);
    for (int frame = 0; frame < 5; ++frame) {
      IrFrameTruth truth;
      const cv::Mat image = synthetic::render_ir_frame(scene, frame, 100 + scene_index, &truth);
      detector.detect(image, detection);
      ASSERT_EQ(detection.verdict, FrameVerdict::usable);
      const FlameCandidate* found = nearest(detection, truth.flames[0].base_centre_px, 20.0);
      ASSERT_NE(found, nullptr) << "scene " << scene_index << " frame " << frame;
      const double error_px = cv::norm(found->bottom_px - truth.flames[0].base_centre_px);
      EXPECT_LE(error_px, 2.0) << "scene " << scene_index << " frame " << frame << " height "
                               << truth.flames[0].height_px;
      worst_px = std::max(worst_px, error_px);
      ++measured;
    }
  }
  EXPECT_EQ(measured, 300);
  RecordProperty("worst_base_error_px", std::to_string(worst_px));
}

TEST(FlameDetection, AtLeast99PercentOfFlameFramesDetectedWithNoiseSigma3) {
  std::mt19937 rng(23);
  FlameDetector detector;
  FlameDetection detection;
  int frames = 0;
  int detected = 0;
  for (int scene_index = 0; scene_index < 50; ++scene_index) {
    IrScene scene;
    scene.flames = {random_flame(rng, scene.size)};
    scene.imaging.noise_sigma = 3.0;
    for (int frame = 0; frame < 10; ++frame) {
      IrFrameTruth truth;
      const cv::Mat image = synthetic::render_ir_frame(scene, frame, 500 + scene_index, &truth);
      detector.detect(image, detection);
      ++frames;
      if (nearest(detection, truth.flames[0].base_centre_px, 4.0) != nullptr) ++detected;
    }
  }
  EXPECT_GE(detected, static_cast<int>(0.99 * frames)) << detected << " of " << frames;
}

TEST(FlameDetection, NoConfirmedFlameOver1000DistractorOnlyFrames) {
  std::mt19937 rng(37);
  FlameDetector detector;
  FlameDetection detection;
  int frames = 0;
  for (int sequence = 0; sequence < 20; ++sequence) {
    IrScene scene;
    scene.distractors = daylight_distractors(rng, scene.size);
    scene.imaging.noise_sigma = 3.0;
    scene.imaging.exposure_gain = 0.9 + 0.05 * (sequence % 5);
    FlameTracker tracker;
    for (int frame = 0; frame < 50; ++frame, ++frames) {
      const cv::Mat image = synthetic::render_ir_frame(scene, frame, 900 + sequence);
      detector.detect(image, detection);
      ASSERT_EQ(detection.verdict, FrameVerdict::usable);
      tracker.update(detection, image.size());
      ASSERT_FALSE(tracker.any_confirmed()) << "sequence " << sequence << " frame " << frame;
    }
  }
  EXPECT_EQ(frames, 1000);
}

TEST(FlameDetection, SteadyHotObjectIsACandidateButNeverConfirmed) {
  IrScene scene;
  scene.distractors = {{DistractorKind::hot_object, {700.0, 400.0}, 40.0}};
  scene.imaging.noise_sigma = 2.0;
  FlameDetector detector;
  FlameDetection detection;
  FlameTracker tracker;
  FlameTrackerParams no_flicker_cue;
  no_flicker_cue.require_flicker = false;
  FlameTracker shape_only(no_flicker_cue);
  int candidate_frames = 0;
  for (int frame = 0; frame < 300; ++frame) {
    const cv::Mat image = synthetic::render_ir_frame(scene, frame, 77);
    detector.detect(image, detection);
    candidate_frames += detection.candidates.empty() ? 0 : 1;
    tracker.update(detection, image.size());
    shape_only.update(detection, image.size());
    ASSERT_FALSE(tracker.any_confirmed()) << "frame " << frame;
  }
  // It is bright and compact like a flame: only its steadiness gives it away.
  EXPECT_EQ(candidate_frames, 300);
  EXPECT_TRUE(shape_only.any_confirmed());
}

TEST(FlameDetection, RealFlameConfirmedWithinTheWindowAndKeepsItsId) {
  IrScene scene;
  Flame flame;
  flame.base_centre_px = {500.0, 500.0};
  flame.width_px = 40.0;
  flame.height_px = 60.0;
  flame.flicker = 0.3;
  Flame second = flame;
  second.base_centre_px = {900.0, 300.0};
  second.height_px = 30.0;
  second.width_px = 24.0;
  scene.flames = {flame, second};
  scene.imaging.noise_sigma = 3.0;
  FlameDetector detector;
  FlameDetection detection;
  FlameTracker tracker;
  int confirmed_at = -1;
  std::vector<std::uint32_t> ids;
  for (int frame = 0; frame < 40; ++frame) {
    IrFrameTruth truth;
    const cv::Mat image = synthetic::render_ir_frame(scene, frame, 5, &truth);
    detector.detect(image, detection);
    tracker.update(detection, image.size());
    int confirmed = 0;
    for (const TrackedFlame& tracked : tracker.flames()) confirmed += tracked.confirmed ? 1 : 0;
    if (confirmed == 2 && confirmed_at < 0) confirmed_at = frame;
    if (frame == 10) {
      for (const TrackedFlame& tracked : tracker.flames()) ids.push_back(tracked.id);
    }
  }
  EXPECT_GE(confirmed_at, 4);  // not before 5 frames
  EXPECT_LE(confirmed_at, 6);  // and within the 7-frame window
  ASSERT_EQ(tracker.flames().size(), 2u);
  ASSERT_EQ(ids.size(), 2u);
  for (std::size_t index = 0; index < 2; ++index) EXPECT_EQ(tracker.flames()[index].id, ids[index]);
}

TEST(FlameDetection, ColourFramesAreConvertedToGrey) {
  IrScene scene;
  Flame flame;
  flame.base_centre_px = {640.0, 450.0};
  scene.flames = {flame};
  IrFrameTruth truth;
  const cv::Mat grey = synthetic::render_ir_frame(scene, 0, 3, &truth);
  cv::Mat bgr;
  cv::merge(std::vector<cv::Mat>{grey, grey, grey}, bgr);
  FlameDetector detector;
  FlameDetection detection;
  detector.detect(bgr, detection);
  ASSERT_NE(nearest(detection, truth.flames[0].base_centre_px, 2.0), nullptr);
}

TEST(FlameDetection, BlindedAndDarkFramesAreReportedNotJudged) {
  IrScene scene;
  Flame flame;
  flame.base_centre_px = {640.0, 450.0};
  scene.flames = {flame};
  FlameDetector detector;
  FlameDetection detection;
  scene.imaging.exposure_gain = 16.0;
  detector.detect(synthetic::render_ir_frame(scene, 0, 3), detection);
  EXPECT_EQ(detection.verdict, FrameVerdict::saturated);
  EXPECT_TRUE(detection.candidates.empty());
  scene.imaging.exposure_gain = 0.02;
  detector.detect(synthetic::render_ir_frame(scene, 0, 3), detection);
  EXPECT_EQ(detection.verdict, FrameVerdict::under_exposed);
}

// A far fire: a few pixels across and dimmed by the air (its peak 80 over
// the background, as a knocked-down flame at the monitor's edge): still a
// candidate at the default reduction, its base within two pixels.
TEST(FlameDetection, AFarFireAFewPixelsAcrossIsACandidate) {
  FlameDetector detector;
  FlameDetection detection;
  int found = 0;
  for (int frame = 0; frame < 10; ++frame) {
    IrScene scene;
    scene.imaging.noise_sigma = 3.0;
    Flame flame;
    flame.base_centre_px = {641.3, 402.0};
    flame.width_px = 4.0;
    flame.height_px = 6.0;
    flame.peak_intensity = 18.0 + 80.0;
    flame.flicker = 0.4;
    scene.flames = {flame};
    IrFrameTruth truth;
    const cv::Mat image = synthetic::render_ir_frame(scene, frame, 71, &truth);
    detector.detect(image, detection);
    if (nearest(detection, truth.flames[0].base_centre_px, 2.0) != nullptr) ++found;
  }
  EXPECT_GE(found, 9);
}

// A puff shed just above a flame is part of it: one candidate, the flame's
// base kept, its box grown up to the puff.
TEST(FlameDetection, APuffShedAboveAFlameIsPartOfThatFlame) {
  IrScene scene;
  Flame flame;
  flame.base_centre_px = {600.0, 500.0};
  flame.width_px = 40.0;
  flame.height_px = 70.0;
  flame.flicker = 0.0;
  Flame puff = flame;
  puff.base_centre_px = {605.0, 500.0 - 70.0 - 18.0};
  puff.width_px = 14.0;
  puff.height_px = 16.0;
  scene.flames = {flame, puff};
  IrFrameTruth truth;
  const cv::Mat image = synthetic::render_ir_frame(scene, 0, 73, &truth);
  FlameDetector detector;
  FlameDetection detection;
  detector.detect(image, detection);
  ASSERT_EQ(detection.candidates.size(), 1U);
  const FlameCandidate& found = detection.candidates[0];
  EXPECT_NEAR(found.bottom_px.y, 500.0, 2.0);
  EXPECT_NEAR(found.bottom_px.x, 600.0, 2.0);
  EXPECT_LE(found.bbox_px.y, truth.flames[1].bbox_px.y + 2);
  // A second fire beside it, not above, stays a fire of its own.
  scene.flames[1].base_centre_px = {700.0, 500.0};
  detector.detect(synthetic::render_ir_frame(scene, 0, 73), detection);
  EXPECT_EQ(detection.candidates.size(), 2U);
}

TEST(FlameDetection, SmallerResolutionsWork) {
  IrScene scene;
  scene.size = {640, 360};
  Flame flame;
  flame.base_centre_px = {320.0, 250.0};
  flame.width_px = 16.0;
  flame.height_px = 22.0;
  scene.flames = {flame};
  scene.imaging.noise_sigma = 2.0;
  IrFrameTruth truth;
  FlameDetector detector;
  FlameDetection detection;
  detector.detect(synthetic::render_ir_frame(scene, 0, 9, &truth), detection);
  EXPECT_NE(nearest(detection, truth.flames[0].base_centre_px, 2.0), nullptr);
}

}  // namespace
}  // namespace firetrack::vision
