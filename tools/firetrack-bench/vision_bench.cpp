// The detectors on synthetic frames, one core, with plain passes over the
// same frames as baselines: read detection time as a ratio to them.

#include <benchmark/benchmark.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "firetrack/synthetic/synthetic_frames.hpp"
#include "firetrack/vision/flame_detector.hpp"
#include "firetrack/vision/landing_detector.hpp"
#include "firetrack/vision/landing_video.hpp"
#include "firetrack/vision/water_off_reference.hpp"

namespace {

using namespace firetrack;
// The reference on with 5 frames (the default is off).
const vision::WaterOffReferenceParams kReferenceOn = [] {
  vision::WaterOffReferenceParams params;
  params.frames = 5;
  return params;
}();

cv::Mat ir_frame(cv::Size size) {
  synthetic::IrScene scene;
  scene.size = size;
  const double scale = size.height / 720.0;
  synthetic::Flame flame;
  flame.base_centre_px = {0.45 * size.width, 0.7 * size.height};
  flame.width_px = 40.0 * scale;
  flame.height_px = 60.0 * scale;
  synthetic::Flame small = flame;
  small.base_centre_px = {0.7 * size.width, 0.4 * size.height};
  small.width_px = 16.0 * scale;
  small.height_px = 22.0 * scale;
  scene.flames = {flame, small};
  scene.distractors = {
      {synthetic::DistractorKind::sun_glare, {0.15 * size.width, 0.8 * size.height}, 160.0 * scale},
      {synthetic::DistractorKind::white_shirt,
       {0.25 * size.width, 0.4 * size.height},
       90.0 * scale},
      {synthetic::DistractorKind::hot_object,
       {0.85 * size.width, 0.65 * size.height},
       40.0 * scale}};
  scene.imaging.noise_sigma = 3.0;
  return synthetic::render_ir_frame(scene, 0, 1);
}

cv::Mat visible_frame(synthetic::Jet* jet_out, bool has_jet = true) {
  synthetic::VisibleScene scene;
  scene.has_jet = has_jet;
  scene.jet.nozzle_px = {600.0, 719.0};
  scene.jet.landing_px = {700.0, 300.0};
  scene.jet.bend_px = 20.0;
  scene.jet.splash_radius_px = 24.0;
  scene.flames = {synthetic::Flame{{760.0, 330.0}, 30.0, 36.0, 240.0, 0.3}};
  scene.distractors = {{synthetic::DistractorKind::sun_glare, {200.0, 550.0}, 160.0},
                       {synthetic::DistractorKind::puddle, {900.0, 600.0}, 140.0},
                       {synthetic::DistractorKind::car, {1000.0, 200.0}, 220.0}};
  scene.imaging.noise_sigma = 3.0;
  *jet_out = scene.jet;
  return synthetic::render_visible_frame(scene, 0, 1);
}

void BM_BaselineCopy(benchmark::State& state, cv::Mat frame) {
  cv::setNumThreads(1);
  cv::Mat copy = frame.clone();
  for (auto _ : state) {
    frame.copyTo(copy);
    benchmark::DoNotOptimize(copy.data);
    benchmark::ClobberMemory();
  }
}

void BM_BaselineSum(benchmark::State& state, cv::Mat frame) {
  cv::setNumThreads(1);
  for (auto _ : state) {
    cv::Scalar sum = cv::sum(frame);
    benchmark::DoNotOptimize(sum);
  }
}

void BM_FlameDetect(benchmark::State& state, cv::Mat frame) {
  cv::setNumThreads(1);
  vision::FlameDetector detector;
  vision::FlameDetection detection;
  for (auto _ : state) {
    detector.detect(frame, detection);
    benchmark::DoNotOptimize(detection.candidates.data());
  }
  state.counters["candidates"] = static_cast<double>(detection.candidates.size());
}

// The single-image detector over one frame, with the water on or off; the
// last detection, for the case's counters.
vision::JetDetection detect_single_image(benchmark::State& state, bool water_on) {
  cv::setNumThreads(1);
  synthetic::Jet jet;
  const cv::Mat frame = visible_frame(&jet, water_on);
  vision::LandingPointDetector detector;
  vision::JetDetection detection;
  for (auto _ : state) {
    detector.detect(frame, jet.nozzle_px, detection);
    benchmark::DoNotOptimize(detection.landing_px);
  }
  return detection;
}

void BM_JetDetect(benchmark::State& state) {
  state.counters["found"] = detect_single_image(state, true).found ? 1.0 : 0.0;
}

// A frame with the water off: no jet region, so the trace along the jet's
// own direction runs too (and finds nothing).
void BM_JetDetectNoWater(benchmark::State& state) {
  state.counters["jet_found"] = detect_single_image(state, false).jet_found ? 1.0 : 0.0;
}

// Over a video: the change against the water-off reference (built once,
// before the loop), the trace over it and the splash.
void BM_VideoJetDetect(benchmark::State& state) {
  cv::setNumThreads(1);
  synthetic::Jet jet;
  const cv::Mat water_off = visible_frame(&jet, false);
  const cv::Mat frame = visible_frame(&jet);
  vision::VideoLandingParams params;
  params.reference_frames = 1;
  vision::VideoLandingDetector detector(params, jet.nozzle_px);
  vision::VideoLanding landing;
  detector.process(water_off, landing);
  for (auto _ : state) {
    detector.process(frame, landing);
    benchmark::DoNotOptimize(landing.landing_px);
  }
  state.counters["landing_in_view"] = landing.landing_in_view ? 1.0 : 0.0;
  state.counters["error_px"] = cv::norm(landing.landing_px - jet.landing_px);
}

// The controller's path in the loop (issue 18.1): the water-off reference
// (5 frames, kept and frozen before the loop) as seen at the frame's
// orientation, and the frame judged against it. range(0) ("turning") = 0:
// the view as at the reference (the steady aim, no resampling); 1: a new
// orientation every frame, so that every frame resamples the reference
// (K R K^-1 by warpPerspective), the worst case, as after each aim
// correction. range(1) ("region") = 0: the whole frame judged and
// resampled; 1: only the controller's search region about the nozzle and
// the landing it expects (here the true landing 20 px off, as a jet
// model's error), as LandingByChange does.
void BM_ReferenceJetDetect(benchmark::State& state) {
  cv::setNumThreads(1);
  synthetic::Jet jet;
  const cv::Mat water_off = visible_frame(&jet, false);
  const cv::Mat frame = visible_frame(&jet);
  const cv::Matx33d camera{1100.0, 0.0, 639.5, 0.0, 1100.0, 359.5, 0.0, 0.0, 1.0};
  vision::WaterOffReference reference(kReferenceOn, camera, frame.size());
  const vision::CameraRotation at_reference = vision::CameraRotation::eye();
  for (int k = 0; k < 5; ++k) reference.offer(water_off, at_reference);
  reference.freeze();
  // Two orientations 0.1 and 0.2 deg about the camera's x axis from the
  // reference's, and the frame as seen at each (the view turned with them).
  std::vector<vision::CameraRotation> orientations;
  std::vector<cv::Mat> frames;
  for (const double angle : {0.1 * CV_PI / 180.0, 0.2 * CV_PI / 180.0}) {
    orientations.push_back({1.0, 0.0, 0.0, 0.0, std::cos(angle), -std::sin(angle), 0.0,
                            std::sin(angle), std::cos(angle)});
    cv::Mat turned;
    cv::warpPerspective(frame, turned,
                        vision::rotation_homography(camera, at_reference, orientations.back()),
                        frame.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    frames.push_back(turned);
  }
  vision::VideoLandingParams params;
  params.require_splash = true;
  vision::VideoLandingDetector detector(params, jet.nozzle_px);
  vision::VideoLanding landing;
  const bool turning = state.range(0) == 1;
  const cv::Rect region = state.range(1) == 1 ? vision::landing_search_region(
                                                    frame.size(), jet.nozzle_px,
                                                    {jet.landing_px + cv::Point2d(12.0, -16.0)})
                                              : cv::Rect();
  std::size_t frame_index = 0;
  for (auto _ : state) {
    const std::size_t which = frame_index++ % 2;
    const vision::CameraRotation& now = turning ? orientations[which] : at_reference;
    const cv::Mat* uncovered = nullptr;
    const cv::Mat* view = reference.view_at(now, &uncovered, region);
    if (!view) {
      state.SkipWithError(reference.note().c_str());
      break;
    }
    detector.process_against(turning ? frames[which] : frame, *view, *uncovered, jet.nozzle_px,
                             landing, region);
    benchmark::DoNotOptimize(landing.landing_px);
  }
  state.counters["landing_in_view"] = landing.landing_in_view ? 1.0 : 0.0;
  state.counters["region_share"] =
      region.empty() ? 1.0 : static_cast<double>(region.area()) / frame.size().area();
  // Against where the turn put it (the last frame's orientation).
  const cv::Matx33d last_turn = vision::rotation_homography(
      camera, at_reference, turning ? orientations[(frame_index + 1) % 2] : at_reference);
  const cv::Vec3d truth = last_turn * cv::Vec3d(jet.landing_px.x, jet.landing_px.y, 1.0);
  state.counters["error_px"] =
      cv::norm(landing.landing_px - cv::Point2d(truth[0] / truth[2], truth[1] / truth[2]));
}

// The reference taken as the valve opens: the per-pixel median of 5 kept
// frames, once per opening.
void BM_ReferenceFreeze(benchmark::State& state) {
  cv::setNumThreads(1);
  synthetic::Jet jet;
  const cv::Mat water_off = visible_frame(&jet, false);
  const cv::Matx33d camera{1100.0, 0.0, 639.5, 0.0, 1100.0, 359.5, 0.0, 0.0, 1.0};
  vision::WaterOffReference reference(kReferenceOn, camera, water_off.size());
  for (auto _ : state) {
    state.PauseTiming();
    for (int k = 0; k < 5; ++k) reference.offer(water_off, vision::CameraRotation::eye());
    state.ResumeTiming();
    reference.freeze();
    benchmark::DoNotOptimize(reference.reference().data);
  }
}

void BM_BaselineCopyVisible(benchmark::State& state) {
  synthetic::Jet jet;
  BM_BaselineCopy(state, visible_frame(&jet));
}
void BM_BaselineSumVisible(benchmark::State& state) {
  synthetic::Jet jet;
  BM_BaselineSum(state, visible_frame(&jet));
}

// The generator itself: tests render thousands of frames.
void BM_RenderIrFrame720p(benchmark::State& state) {
  cv::setNumThreads(1);
  for (auto _ : state) {
    cv::Mat frame = ir_frame({1280, 720});
    benchmark::DoNotOptimize(frame.data);
  }
}

void BM_RenderVisibleFrame720p(benchmark::State& state) {
  cv::setNumThreads(1);
  synthetic::Jet jet;
  for (auto _ : state) {
    cv::Mat frame = visible_frame(&jet);
    benchmark::DoNotOptimize(frame.data);
  }
}

}  // namespace

BENCHMARK(BM_RenderIrFrame720p);
BENCHMARK(BM_RenderVisibleFrame720p);
BENCHMARK_CAPTURE(BM_BaselineCopy, ir_720p, ir_frame({1280, 720}));
BENCHMARK_CAPTURE(BM_BaselineSum, ir_720p, ir_frame({1280, 720}));
BENCHMARK_CAPTURE(BM_FlameDetect, ir_720p, ir_frame({1280, 720}));
BENCHMARK_CAPTURE(BM_BaselineCopy, ir_1080p, ir_frame({1920, 1080}));
BENCHMARK_CAPTURE(BM_BaselineSum, ir_1080p, ir_frame({1920, 1080}));
BENCHMARK_CAPTURE(BM_FlameDetect, ir_1080p, ir_frame({1920, 1080}));
BENCHMARK(BM_BaselineCopyVisible);
BENCHMARK(BM_BaselineSumVisible);
BENCHMARK(BM_JetDetect);
BENCHMARK(BM_JetDetectNoWater);
BENCHMARK(BM_VideoJetDetect);
BENCHMARK(BM_ReferenceJetDetect)->ArgNames({"turning", "region"})->ArgsProduct({{0, 1}, {0, 1}});
BENCHMARK(BM_ReferenceFreeze);
