// The flame detector on arbitrary frames (grey or BGR, 1x1 to 320x240,
// padded rows), at each reduction the configuration allows. Besides
// crashes and undefined behaviour it checks what the controller relies on:
// candidates inside the frame with finite pixels and a confidence in 0..1,
// and the same answer when the same frame comes again (the detector keeps
// only buffers between frames).
//
// Input: byte 0, the reduction (1 + byte % 4); then the frame (fuzz_image.hpp).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "firetrack/vision/flame_detector.hpp"
#include "fuzz_image.hpp"

namespace {

using firetrack::vision::FlameCandidate;
using firetrack::vision::FlameDetection;

bool finite_inside(const cv::Point2d& point, const cv::Size& size) {
  return std::isfinite(point.x) && std::isfinite(point.y) && point.x >= -1.0 && point.y >= -1.0 &&
         point.x <= size.width + 1.0 && point.y <= size.height + 1.0;
}

void check(const FlameDetection& detection, const cv::Size& size) {
  const cv::Rect frame({0, 0}, size);
  for (const FlameCandidate& candidate : detection.candidates) {
    if (!finite_inside(candidate.bottom_px, size) || !finite_inside(candidate.centroid_px, size) ||
        (candidate.bbox_px & frame) != candidate.bbox_px || !(candidate.confidence >= 0.0) ||
        !(candidate.confidence <= 1.0)) {
      std::abort();
    }
  }
}

bool same(const FlameDetection& a, const FlameDetection& b) {
  if (a.verdict != b.verdict || a.candidates.size() != b.candidates.size()) return false;
  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    if (a.candidates[i].bottom_px != b.candidates[i].bottom_px ||
        a.candidates[i].bbox_px != b.candidates[i].bbox_px) {
      return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static firetrack::fuzz::GuardedBytes memory(firetrack::fuzz::kMaxFrameBytes);
  firetrack::fuzz::FuzzInput input(data, size);
  firetrack::vision::FlameDetectorParams params;
  params.reduction = 1 + input.byte() % 4;
  const cv::Mat frame = firetrack::fuzz::fuzz_frame(input, memory);

  firetrack::vision::FlameDetector detector(params);
  FlameDetection first;
  detector.detect(frame, first);
  check(first, frame.size());
  FlameDetection again;
  detector.detect(frame, again);
  if (!same(first, again)) std::abort();
  return 0;
}
