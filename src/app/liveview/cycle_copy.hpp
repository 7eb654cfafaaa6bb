#pragma once
// One control cycle as the live view shows it: the frame's pixels, what
// the controller detected on it, and its status. Filled on the control
// thread into the mailbox's one slot, whose buffers are reused from one
// copy to the next, so that the steady state allocates nothing.

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <vector>

#include "firetrack/app/daemon/daemon.hpp"
#include "firetrack/control/controller.hpp"

namespace firetrack::app::liveview {

struct FlameMark {
  cv::Rect box_px;
  cv::Point2d base_px;
};

struct FireCopy {
  Eigen::Vector2d ground_m = Eigen::Vector2d::Zero();
  bool inside_radius = true;
  bool reachable = true;
  bool water = false;
  bool out_of_reach = false;
  bool out = false;
};

struct CycleCopy {
  // The frame, where one was copied (only while a stream client watches).
  bool has_frame = false;
  cv::Mat pixels;  // CV_8UC1 (IR filter) or CV_8UC3 (BGR, visible)
  std::uint64_t frame_sequence = 0;
  hal::FilterPosition frame_filter = hal::FilterPosition::unknown;
  // What the controller found on frames of this kind: flames on IR frames,
  // the jet on visible ones.
  std::vector<FlameMark> flames;
  bool jet_found = false;
  std::vector<cv::Point2d> jet_points;  // nozzle first
  cv::Point2d landing_px;
  cv::Point2d splash_centre_px;
  double splash_radius_px = 0.0;
  std::optional<cv::Point2d> predicted_nozzle_px;

  control::ControllerStatus status;
  geometry::JointAngles command;
  std::vector<FireCopy> fires;
  DaemonStatus daemon;

  // The last incident's transitions, copied only when the controller's
  // list changed; `timeline_changed` until the encoder has taken them.
  bool timeline_changed = false;
  std::vector<control::TransitionRecord> timeline;
};

// At most this many transitions of one incident are shown (the latest).
inline constexpr std::size_t kMaxTimelineEntries = 200;

void copy_status(const control::Controller& controller, const DaemonStatus& daemon,
                 CycleCopy& copy);
// The cycle's frame and its detections; has_frame false where the camera
// delivered none this cycle.
void copy_frame(const control::Controller& controller, CycleCopy& copy);
// The transitions since the last alarm was raised (all of them before the
// first alarm), at most kMaxTimelineEntries.
void copy_timeline(const control::Controller& controller,
                   std::vector<control::TransitionRecord>& timeline);

}  // namespace firetrack::app::liveview
