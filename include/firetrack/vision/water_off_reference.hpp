#pragma once
// The water-off reference the controller keeps (issue 18.1): the last few
// frames of the visible view before the valve opens, each with the
// camera's orientation at its capture. When the valve opens they become
// the reference (their per-pixel median, each first turned to the newest
// frame's orientation). A frame judged later at another orientation sees
// the reference turned to its own: for a camera turning about its centre,
// a pixel maps by the homography K R K^-1 (rotation_homography). A view
// turned too far, or left with too little of the reference in it, drops
// the reference, with a note saying why.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace firetrack::vision {

struct WaterOffReferenceParams {
  // Frames kept for the reference (their per-pixel median). 0 turns the
  // reference off: the landing is found from single images only. Off by
  // default for a site without the key, and in config/sim.toml: its far
  // landings are nearer the water than the single image's on the paper's
  // scenarios, but the 30-trial campaign is worse with it on (docs/vision.md,
  // "Not yet on by default").
  int frames = 0;
  // Before opening, the controller waits up to this long for `frames`
  // frames of the still view (after that it opens with what it has).
  double max_wait_s = 0.4;
  // Frames within this of the newest orientation are the same view.
  double still_deg = 0.05;
  // The view turned more than this since the reference: dropped (a turn
  // this large about a joint is no longer a turn about the camera's centre,
  // and the ground seen changes).
  double max_turn_deg = 6.0;
  // Less than this share of the frame left covered by the turned
  // reference: dropped.
  double min_overlap = 0.6;
  // The landing point over this many frames: their median, with its spread.
  int window_frames = 9;
};

// The orientation of a camera: camera axes (OpenCV: x right, y down, z
// forward) to the ground frame.
using CameraRotation = cv::Matx33d;

// The homography from a pixel seen at orientation `from` to where the same
// direction is seen at orientation `to`, for an undistorted pinhole camera
// of matrix K turning about its centre: K to^T from K^-1.
cv::Matx33d rotation_homography(const cv::Matx33d& camera_matrix, const CameraRotation& from,
                                const CameraRotation& to);

// The angle between two orientations, deg.
double turn_between_deg(const CameraRotation& a, const CameraRotation& b);

enum class ReferenceState {
  none,     // no reference taken (nothing kept before the valve opened)
  valid,    // the reference holds for the view now
  dropped,  // there was one, but the view changed too much to compensate
};

class WaterOffReference {
 public:
  // camera_matrix: K of the camera, frame_size its frames' size.
  WaterOffReference(const WaterOffReferenceParams& params, const cv::Matx33d& camera_matrix,
                    cv::Size frame_size);

  bool enabled() const { return params_.frames > 0; }
  const WaterOffReferenceParams& params() const { return params_; }

  // A frame of the view with the water off (CV_8UC1 or CV_8UC3 of the
  // frame size, else std::invalid_argument), and the camera's orientation
  // at its capture. The newest `frames` are kept.
  void offer(const cv::Mat& frame, const CameraRotation& at_capture);
  // Kept frames within still_deg of the newest one's orientation.
  int still_frames() const;
  int kept_frames() const { return kept_count_; }

  // The valve opens: the kept frames within max_turn_deg of the newest
  // become the reference, and the kept frames are emptied. False (state
  // none, with its note) where none were kept.
  bool freeze();
  // No reference and no kept frames (note: why).
  void forget(const std::string& why);

  // The reference as seen at orientation `now`, and the pixels it does not
  // cover (255) in `uncovered` (empty where it covers all): turned by
  // rotation_homography where the view has turned (the turn is kept for the
  // next frame at the same orientation). Null where there is no valid
  // reference, or where the view has changed too much (state dropped, note
  // says why). `region` (empty: the whole frame) is the part of the frame
  // that will be judged: a turned view is resampled only there, and the
  // rest is uncovered. The resampling is most of a turned frame's cost.
  const cv::Mat* view_at(const CameraRotation& now, const cv::Mat** uncovered,
                         const cv::Rect& region = {});

  ReferenceState state() const { return state_; }
  // Why there is no valid reference; empty while valid.
  const std::string& note() const { return note_; }
  // The orientation the reference was taken at.
  const CameraRotation& orientation() const { return orientation_; }
  // The reference at its own orientation (empty when none).
  const cv::Mat& reference() const { return reference_; }

 private:
  WaterOffReferenceParams params_;
  cv::Matx33d camera_matrix_;
  cv::Size frame_size_;
  // The ring of kept frames (grey) and their orientations.
  std::vector<cv::Mat> kept_;
  std::vector<CameraRotation> kept_orientation_;
  int kept_next_ = 0;
  int kept_count_ = 0;
  ReferenceState state_ = ReferenceState::none;
  std::string note_ = "no water-off frame kept yet";
  cv::Mat reference_;
  cv::Mat reference_uncovered_;
  bool reference_has_uncovered_ = false;
  // The share of the frame the kept frames, as turned, left uncovered.
  double reference_uncovered_share_ = 0.0;
  const cv::Mat no_uncovered_;  // empty: nothing to mask
  CameraRotation orientation_ = CameraRotation::eye();
  // The last turned view and the orientation it is for.
  cv::Mat turned_;
  cv::Mat turned_uncovered_;
  CameraRotation turned_for_ = CameraRotation::eye();
  cv::Rect turned_region_;  // the part of turned_ resampled
  bool turned_valid_ = false;
};

}  // namespace firetrack::vision
