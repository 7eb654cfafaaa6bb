#pragma once
// firetrack-detect evaluate's reference mode: what the controller does
// while it sprays (control::LandingByChange, docs/vision.md "Landing by
// change in the loop"). Before each water-on frame the same world is drawn
// with the water off a moment earlier, a few frames as the controller keeps
// them before it opens the valve (the same view with the still robot's
// small jitter, fresh sensor noise, the fire's flicker and auto exposure
// still settling); they become the reference as the valve opens, and the
// water-on frame is judged by change against it, turned to its view.

#include <cstdint>
#include <opencv2/core.hpp>

#include "firetrack/sim/still_jet_frame.hpp"
#include "firetrack/vision/landing_detector.hpp"

namespace firetrack::tools {

struct ReferenceJudgement {
  // A reference held for the frame's view (else the controller would have
  // judged the single image alone).
  bool reference_valid = false;
  // As the controller's judge() fills it: found only for a landing with its
  // splash in the change.
  vision::JetDetection detection;
};

// Draws `frames` water-off frames of `scene` (as the controller keeps them)
// and judges `frame`, the water-on frame of the same scene, against them.
// `draw_seed` and `index` seed the jitter and exposure drift; `frame_index`
// is the water-on frame's index for the renderer (the water-off frames take
// others, so their noise is their own).
ReferenceJudgement judge_by_reference(const sim::StillJetScene& scene, int frames,
                                      std::uint64_t draw_seed, std::uint64_t index,
                                      const cv::Mat& frame, const cv::Point2d& nozzle_px,
                                      sim::StillJetRenderer& renderer);

}  // namespace firetrack::tools
