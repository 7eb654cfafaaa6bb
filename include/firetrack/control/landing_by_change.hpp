#pragma once
// The landing point found by change in the loop (issue 18.1): the
// controller keeps water-off frames of the view from before it opens the
// valve (vision::WaterOffReference), and judges each visible frame while
// the water flows against them, turned to the frame's orientation
// (vision::VideoLandingDetector::process_against). Where there is no valid
// reference the landing is found from the single image, as before.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "firetrack/geometry/kinematics.hpp"
#include "firetrack/geometry/localisation.hpp"
#include "firetrack/hal/clock.hpp"
#include "firetrack/vision/landing_detector.hpp"
#include "firetrack/vision/landing_video.hpp"
#include "firetrack/vision/water_off_reference.hpp"

namespace firetrack::control {

enum class LandingMethod : std::uint8_t {
  none,                 // no visible frame judged yet
  water_off_reference,  // by change against the water-off reference
  single_image,         // from the frame alone (no valid reference)
};

const char* name(LandingMethod method);

// The landing evidence of the last visible frame judged, for the status,
// the incident record and the simulator's report.
struct LandingEvidence {
  LandingMethod method = LandingMethod::none;
  // A reference is held for the view now; where not, why not (it was
  // never taken, or the view changed too much to compensate).
  bool reference_valid = false;
  std::string reference_note;
  // By the reference: the median of the landings found over the window
  // (vision.reference window_frames), how many there were and their spread
  // (the median distance from the median), in the image and on the ground.
  std::optional<Eigen::Vector2d> window_landing_m;
  double window_spread_px = 0.0;
  double window_spread_m = 0.0;
  int window_landings = 0;
  // Counts since start: frames whose landing was found by the reference,
  // frames judged from the single image (with no valid reference, or where
  // the reference found no landing: those counted apart too), references
  // taken and dropped.
  std::uint64_t frames_by_reference = 0;
  std::uint64_t frames_by_single_image = 0;
  std::uint64_t frames_reference_found_none = 0;
  std::uint64_t references_taken = 0;
  std::uint64_t references_dropped = 0;
  // Openings with the reference on but no water-off frame kept.
  std::uint64_t openings_without_reference = 0;
};

class LandingByChange {
 public:
  LandingByChange(const vision::WaterOffReferenceParams& params,
                  const geometry::GroundLocaliser& localiser);

  // Each cycle: `water_off`, the valve is shut and the flow switch reads
  // none; `frame`, a visible frame the controller trusts (or null), with
  // the joints at its capture. The frame is kept once the water has been
  // off for dry_after_s (the water in the air has landed).
  void offer(const cv::Mat* frame, const geometry::JointAngles& at_capture, bool water_off,
             hal::Timestamp now, double dry_after_s);
  // Before opening the valve: whether the reference has its frames of the
  // still view, or the wait (max_wait_s, from the first call) is over.
  bool ready_to_open(hal::Timestamp now);
  // The valve opens: the kept frames become the reference.
  void valve_opening(LandingEvidence& evidence);

  // The frame judged against the reference turned to its view: true with
  // `detection` filled as the single-image detector would (found and
  // status landed only for a landing with its splash in the change), the
  // window's figures in `evidence`. False where there is no valid reference.
  // The caller judges the single image where this is false or found none.
  // `expected_landing_px` (the jet model's landing in this frame, where it
  // has one) bounds, with the last landing found, where the change is looked
  // for (vision::landing_search_region): a turned view is resampled only
  // there.
  bool judge(const cv::Mat& frame, const geometry::JointAngles& at_capture,
             const cv::Point2d& nozzle_px, const geometry::JointAngles& command,
             vision::JetDetection& detection, LandingEvidence& evidence,
             const std::optional<cv::Point2d>& expected_landing_px = std::nullopt);

  const vision::WaterOffReference& reference() const { return reference_; }
  vision::WaterOffReference& reference() { return reference_; }
  const vision::VideoLanding& last() const { return last_; }
  // The camera's orientation at these joints (camera axes to ground).
  vision::CameraRotation orientation(const geometry::JointAngles& joints) const;

 private:
  const geometry::GroundLocaliser& localiser_;
  vision::WaterOffReference reference_;
  vision::VideoLandingDetector detector_;
  vision::VideoLanding last_;
  std::optional<hal::Timestamp> dry_since_;
  std::optional<hal::Timestamp> waiting_since_;
  std::optional<hal::Timestamp> last_wait_call_;
  std::optional<geometry::JointAngles> window_command_;
  // The last landing found since the valve opened.
  std::optional<cv::Point2d> last_landing_px_;
};

}  // namespace firetrack::control
