// The landing point detector on arbitrary frames (grey or BGR, 1x1 to
// 320x240, padded rows) with an arbitrary nozzle pixel, inside the frame
// or anywhere around it (the controller predicts it from the geometry), at
// each reduction the configuration allows. Besides crashes and undefined
// behaviour it checks that a landing point reported is finite with a
// confidence of at least the minimum, and that the same frame gives the
// same answer again (the detector keeps only buffers between frames).
//
// Input: byte 0, the reduction (1 + byte % 4); the nozzle's u and v (2 bytes
// each, signed, in 1/8 px); then the frame (fuzz_image.hpp).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "firetrack/vision/landing_detector.hpp"
#include "fuzz_image.hpp"

namespace {

using firetrack::vision::JetDetection;

double eighths(std::uint16_t raw) { return static_cast<std::int16_t>(raw) / 8.0; }

bool finite(const cv::Point2d& point) { return std::isfinite(point.x) && std::isfinite(point.y); }

void check(const JetDetection& detection, double min_confidence) {
  if (!(detection.confidence >= 0.0) || !(detection.confidence <= 1.0)) std::abort();
  if (detection.found &&
      (!finite(detection.landing_px) || !(detection.confidence >= min_confidence))) {
    std::abort();
  }
  for (const cv::Point2d& point : detection.points) {
    if (!finite(point)) std::abort();
  }
}

bool same(const JetDetection& a, const JetDetection& b) {
  return a.verdict == b.verdict && a.found == b.found && a.status == b.status &&
         a.points.size() == b.points.size() && (!a.found || a.landing_px == b.landing_px);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static firetrack::fuzz::GuardedBytes memory(firetrack::fuzz::kMaxFrameBytes);
  firetrack::fuzz::FuzzInput input(data, size);
  firetrack::vision::LandingDetectorParams params;
  params.reduction = 1 + input.byte() % 4;
  const double nozzle_u = eighths(input.u16());
  const double nozzle_v = eighths(input.u16());
  const cv::Mat frame = firetrack::fuzz::fuzz_frame(input, memory);

  firetrack::vision::LandingPointDetector detector(params);
  JetDetection first;
  detector.detect(frame, {nozzle_u, nozzle_v}, first);
  check(first, params.min_confidence);
  JetDetection again;
  detector.detect(frame, {nozzle_u, nozzle_v}, again);
  if (!same(first, again)) std::abort();
  return 0;
}
