#include "firetrack/control/landing_by_change.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace firetrack::control {

namespace {

cv::Matx33d camera_matrix(const geometry::CameraIntrinsics& intrinsics) {
  return {intrinsics.fx_px,
          0.0,
          intrinsics.cx_px,
          0.0,
          intrinsics.fy_px,
          intrinsics.cy_px,
          0.0,
          0.0,
          1.0};
}

vision::VideoLandingParams change_params(const vision::WaterOffReferenceParams& params) {
  vision::VideoLandingParams change;
  change.window_frames = params.window_frames;
  // The aim tracker's evidence: a splash in the change, not the water's end.
  change.require_splash = true;
  return change;
}

bool same_command(const geometry::JointAngles& a, const geometry::JointAngles& b) {
  return a.theta1_deg == b.theta1_deg && a.theta2_deg == b.theta2_deg;
}

}  // namespace

const char* name(LandingMethod method) {
  switch (method) {
    case LandingMethod::none:
      return "none";
    case LandingMethod::water_off_reference:
      return "water_off_reference";
    case LandingMethod::single_image:
      return "single_image";
  }
  return "none";
}

LandingByChange::LandingByChange(const vision::WaterOffReferenceParams& params,
                                 const geometry::GroundLocaliser& localiser)
    : localiser_(localiser),
      reference_(
          params, camera_matrix(localiser.camera().intrinsics()),
          {localiser.camera().intrinsics().width_px, localiser.camera().intrinsics().height_px}),
      detector_(change_params(params), {0.0, 0.0}) {}

vision::CameraRotation LandingByChange::orientation(const geometry::JointAngles& joints) const {
  const Eigen::Matrix3d rotation = localiser_.kinematics().ground_from_camera(joints).linear();
  vision::CameraRotation out;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) out(row, col) = rotation(row, col);
  }
  return out;
}

void LandingByChange::offer(const cv::Mat* frame, const geometry::JointAngles& at_capture,
                            bool water_off, hal::Timestamp now, double dry_after_s) {
  if (!reference_.enabled()) return;
  if (!water_off) {
    dry_since_.reset();
    return;
  }
  if (!dry_since_) dry_since_ = now;
  // The water of the last opening may still be in the air, or splashing.
  if (!frame || now - *dry_since_ < hal::from_seconds(dry_after_s)) return;
  reference_.offer(*frame, orientation(at_capture));
}

bool LandingByChange::ready_to_open(hal::Timestamp now) {
  if (!reference_.enabled()) return true;
  // A wait is one run of calls: one left off (the state left before the
  // valve opened) does not count toward the next.
  if (!waiting_since_ || !last_wait_call_ || now - *last_wait_call_ > hal::from_seconds(0.5)) {
    waiting_since_ = now;
  }
  last_wait_call_ = now;
  if (reference_.still_frames() >= reference_.params().frames ||
      now - *waiting_since_ >= hal::from_seconds(reference_.params().max_wait_s)) {
    waiting_since_.reset();
    return true;
  }
  return false;
}

void LandingByChange::valve_opening(LandingEvidence& evidence) {
  waiting_since_.reset();
  dry_since_.reset();
  window_command_.reset();
  last_landing_px_.reset();
  detector_.restart_window();
  if (!reference_.enabled()) {
    evidence.reference_valid = false;
    evidence.reference_note = reference_.note();
    return;
  }
  if (reference_.freeze()) {
    ++evidence.references_taken;
  } else {
    ++evidence.openings_without_reference;
  }
  evidence.reference_valid = reference_.state() == vision::ReferenceState::valid;
  evidence.reference_note = reference_.note();
}

bool LandingByChange::judge(const cv::Mat& frame, const geometry::JointAngles& at_capture,
                            const cv::Point2d& nozzle_px, const geometry::JointAngles& command,
                            vision::JetDetection& detection, LandingEvidence& evidence,
                            const std::optional<cv::Point2d>& expected_landing_px) {
  const bool was_valid = reference_.state() == vision::ReferenceState::valid;
  const cv::Mat* uncovered = nullptr;
  std::vector<cv::Point2d> expected;
  if (expected_landing_px) expected.push_back(*expected_landing_px);
  if (last_landing_px_) expected.push_back(*last_landing_px_);
  const cv::Rect region = vision::landing_search_region(frame.size(), nozzle_px, expected);
  const cv::Mat* reference = reference_.view_at(orientation(at_capture), &uncovered, region);
  evidence.reference_valid = reference != nullptr;
  evidence.reference_note = reference_.note();
  if (!reference) {
    if (was_valid) ++evidence.references_dropped;
    return false;
  }
  // A new aim lands elsewhere: the window is this aim's.
  if (!window_command_ || !same_command(*window_command_, command)) {
    detector_.restart_window();
    window_command_ = command;
  }
  detector_.process_against(frame, *reference, *uncovered, nozzle_px, last_, region);

  detection = vision::JetDetection{};
  detection.verdict = vision::FrameVerdict::usable;
  detection.points = last_.points;
  detection.jet_found = last_.jet_found;
  detection.landing_out_of_view = last_.landing_out_of_view;
  detection.exit_px = last_.exit_px;
  if (last_.landing_in_view && last_.splash_found) {
    detection.found = true;
    detection.status = vision::LandingStatus::landed;
    detection.landing_px = last_.landing_px;
    detection.splash_centre_px = last_.landing_px;
    detection.splash_radius_px = last_.splash_radius_px;
    detection.confidence = 1.0;
    last_landing_px_ = last_.landing_px;
  } else if (last_.landing_out_of_view) {
    detection.status = vision::LandingStatus::splash_left_frame;
  } else {
    detection.status =
        last_.jet_found ? vision::LandingStatus::no_splash : vision::LandingStatus::no_jet;
  }

  evidence.window_landings = last_.window_landings;
  evidence.window_spread_px = last_.window_spread_px;
  evidence.window_landing_m.reset();
  evidence.window_spread_m = 0.0;
  if (last_.window_found) {
    const cv::Point2d& median = last_.window_landing_px;
    const auto centre = localiser_.ground_from_pixel({median.x, median.y}, at_capture);
    if (centre && centre->allFinite()) {
      evidence.window_landing_m = *centre;
      // The spread on the ground, the larger of along and across the image:
      // along the range a pixel is many times longer.
      for (const cv::Point2d offset :
           {cv::Point2d(last_.window_spread_px, 0.0), cv::Point2d(0.0, last_.window_spread_px)}) {
        const auto off =
            localiser_.ground_from_pixel({median.x + offset.x, median.y + offset.y}, at_capture);
        if (off && off->allFinite()) {
          evidence.window_spread_m = std::max(evidence.window_spread_m, (*off - *centre).norm());
        }
      }
    }
  }
  return true;
}

}  // namespace firetrack::control
