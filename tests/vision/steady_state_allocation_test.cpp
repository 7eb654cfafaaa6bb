// Steady-state detection allocates (almost) nothing on the C++ heap: the
// detectors keep their buffers and the caller's result vectors keep their
// capacity. Counted by replacing the global operator new in this test
// binary only, with OpenCV on one thread as the control loop runs it.
//
// What remains is inside OpenCV and cannot be avoided while we call it
// (traced with backtraces, OpenCV 4.6): connectedComponentsWithStats
// allocates 2 blocks per call, and 2 more when the number of regions
// changes (it re-creates its stats and centroids outputs), and resize 1.
// Each detector's bound is its own count as measured on these frames (they
// are deterministic: the same count on every run), so one allocation more
// per frame anywhere in its code fails the test (issue 20: a shared bound
// of 5 per frame let the flame detector grow by two unseen).

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

#include "firetrack/synthetic/synthetic_frames.hpp"
#include "firetrack/vision/flame_detector.hpp"
#include "firetrack/vision/landing_detector.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// GCC pairs the inlined replacement new with free() and warns of a
// mismatch; both sides are ours and match (malloc and free).
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* memory = std::malloc(size == 0 ? 1 : size)) return memory;
  throw std::bad_alloc();
}
void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t) noexcept { std::free(memory); }

namespace firetrack::vision {
namespace {

// Measured 2026-12-24 (commit 3dbec01, OpenCV 4.6, one thread): the flame
// detector 12 in 4 warm frames, the landing detector 20 in 4 warm frames
// and 6 in its first frame when sized at construction.
constexpr long kFlameAllocationsPerFrame = 3;
constexpr long kLandingAllocationsPerFrame = 5;
constexpr long kLandingFirstFrameAllocations = 6;

class SteadyStateAllocation : public ::testing::Test {
 protected:
  void SetUp() override {
    threads_ = cv::getNumThreads();
    cv::setNumThreads(1);
  }
  void TearDown() override { cv::setNumThreads(threads_); }

 private:
  int threads_ = 0;
};

TEST_F(SteadyStateAllocation, FlameDetectionAllocatesOnlyInsideOpenCvOnceWarm) {
  synthetic::IrScene scene;
  synthetic::Flame flame;
  flame.base_centre_px = {600.0, 500.0};
  scene.flames = {flame};
  scene.distractors = {{synthetic::DistractorKind::hot_object, {900.0, 300.0}, 40.0}};
  scene.imaging.noise_sigma = 3.0;
  std::vector<cv::Mat> frames;
  for (int index = 0; index < 6; ++index)
    frames.push_back(synthetic::render_ir_frame(scene, index, 1));
  FlameDetector detector;
  FlameDetection detection;
  detector.detect(frames[0], detection);
  detector.detect(frames[1], detection);
  const long before = g_allocations.load();
  for (int index = 2; index < 6; ++index)
    detector.detect(frames[static_cast<std::size_t>(index)], detection);
  const long allocations = g_allocations.load() - before;
  RecordProperty("allocations_in_4_frames", std::to_string(allocations));
  EXPECT_LE(allocations, 4 * kFlameAllocationsPerFrame);
  EXPECT_FALSE(detection.candidates.empty());
}

TEST_F(SteadyStateAllocation, LandingDetectionAllocatesOnlyInsideOpenCvOnceWarm) {
  synthetic::VisibleScene scene;
  scene.jet.nozzle_px = {600.0, 719.0};
  scene.jet.landing_px = {660.0, 320.0};
  scene.imaging.noise_sigma = 3.0;
  std::vector<cv::Mat> frames;
  for (int index = 0; index < 6; ++index)
    frames.push_back(synthetic::render_visible_frame(scene, index, 1));
  LandingPointDetector detector;
  JetDetection detection;
  const long warm_up_start = g_allocations.load();
  detector.detect(frames[0], scene.jet.nozzle_px, detection);
  detector.detect(frames[1], scene.jet.nozzle_px, detection);
  const long before = g_allocations.load();
  for (int index = 2; index < 6; ++index) {
    detector.detect(frames[static_cast<std::size_t>(index)], scene.jet.nozzle_px, detection);
  }
  const long allocations = g_allocations.load() - before;
  // Recorded after counting: recording allocates.
  RecordProperty("allocations_in_2_warm_up_frames", std::to_string(before - warm_up_start));
  RecordProperty("allocations_in_4_frames", std::to_string(allocations));
  EXPECT_LE(allocations, 4 * kLandingAllocationsPerFrame);
  EXPECT_TRUE(detection.found);
}

// Given the frame size at construction, as the controller gives the
// camera's, the detector sizes its buffers there: its first frame
// allocates only inside OpenCV and once for the caller's new point list.
TEST_F(SteadyStateAllocation, LandingDetectorSizedAtConstructionAllocatesNoBufferInItsFirstFrame) {
  synthetic::VisibleScene scene;
  scene.jet.nozzle_px = {600.0, 719.0};
  scene.jet.landing_px = {660.0, 320.0};
  scene.imaging.noise_sigma = 3.0;
  const cv::Mat frame = synthetic::render_visible_frame(scene, 0, 1);
  LandingPointDetector detector(LandingDetectorParams{}, frame.size());
  JetDetection detection;
  const long before = g_allocations.load();
  detector.detect(frame, scene.jet.nozzle_px, detection);
  const long allocations = g_allocations.load() - before;
  RecordProperty("allocations_in_first_frame", std::to_string(allocations));
  EXPECT_LE(allocations, kLandingFirstFrameAllocations);
  EXPECT_TRUE(detection.found);
}

}  // namespace
}  // namespace firetrack::vision
