#include "firetrack/vision/water_off_reference.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace firetrack::vision {

namespace {

// Below this turn the view is the same: no resampling.
constexpr double kSameViewDeg = 0.01;
// Pixels this close to the turned reference's edge count as uncovered:
// bilinear resampling there mixes in the border.
constexpr int kEdgeMarginPx = 2;

// The per-pixel median of the frames, by an odd-even transposition sort of
// whole images (min and max per pair): N passes, vectorised by OpenCV.
void per_pixel_median(std::vector<cv::Mat>& frames, cv::Mat& median) {
  const std::size_t count = frames.size();
  cv::Mat low;
  for (std::size_t pass = 0; pass < count; ++pass) {
    for (std::size_t i = pass % 2; i + 1 < count; i += 2) {
      cv::min(frames[i], frames[i + 1], low);
      cv::max(frames[i], frames[i + 1], frames[i + 1]);
      low.copyTo(frames[i]);
    }
  }
  frames[(count - 1) / 2].copyTo(median);
}

// The image's outline as turned by the homography (a convex
// quadrilateral for any turn that keeps the view in front of the camera),
// shrunk by `margin_px`; false where part of the view is behind the camera.
bool turned_outline(cv::Size size, const cv::Matx33d& homography, double margin_px,
                    std::vector<cv::Point2f>& outline) {
  const double low = margin_px - 0.5;
  const double right = size.width - 0.5 - margin_px;
  const double bottom = size.height - 0.5 - margin_px;
  const cv::Point2d corners[] = {{low, low}, {right, low}, {right, bottom}, {low, bottom}};
  outline.clear();
  for (const cv::Point2d& corner : corners) {
    const cv::Vec3d mapped = homography * cv::Vec3d(corner.x, corner.y, 1.0);
    if (!(mapped[2] > 0.0)) return false;
    outline.emplace_back(static_cast<float>(mapped[0] / mapped[2]),
                         static_cast<float>(mapped[1] / mapped[2]));
  }
  return true;
}

// The share of the frame the image covers once turned: its outline's
// area within the frame, worked out from the four corners rather than
// counted over a resampled mask.
double covered_share(cv::Size size, const cv::Matx33d& homography) {
  std::vector<cv::Point2f> outline;
  if (!turned_outline(size, homography, 0.0, outline)) return 0.0;
  const float right = static_cast<float>(size.width) - 0.5F;
  const float bottom = static_cast<float>(size.height) - 0.5F;
  const std::vector<cv::Point2f> frame{
      {-0.5F, -0.5F}, {right, -0.5F}, {right, bottom}, {-0.5F, bottom}};
  std::vector<cv::Point2f> inside;
  const float area = cv::intersectConvexConvex(outline, frame, inside, true);
  return std::max(0.0, static_cast<double>(area)) / (static_cast<double>(size.area()));
}

// The image turned by the homography, resampled only within `region` of
// the result (the part to be judged); every pixel outside it, and within
// it those the image does not see, is uncovered. `uncovered` may be
// empty: the image covers its whole view.
void turn_image(const cv::Mat& image, const cv::Mat& uncovered, const cv::Matx33d& homography,
                const cv::Rect& region, cv::Mat& turned, cv::Mat& turned_uncovered) {
  turned.create(image.size(), image.type());
  turned_uncovered.create(image.size(), CV_8UC1);
  turned_uncovered.setTo(255);
  // Into the region's own pixels: the homography followed by the shift to
  // the region's corner, written through a header onto the full image.
  const cv::Matx33d to_region =
      cv::Matx33d(1.0, 0.0, -region.x, 0.0, 1.0, -region.y, 0.0, 0.0, 1.0) * homography;
  cv::Mat turned_part = turned(region);
  cv::warpPerspective(image, turned_part, to_region, region.size(), cv::INTER_LINEAR,
                      cv::BORDER_REPLICATE);
  CV_Assert(turned_part.data == turned(region).data);
  cv::Mat uncovered_part = turned_uncovered(region);
  if (uncovered.empty()) {
    // Outside the outline, shrunk by the margin: one polygon, not a second
    // resampling.
    std::vector<cv::Point2f> outline;
    if (!turned_outline(image.size(), to_region, kEdgeMarginPx, outline)) return;  // none covered
    std::vector<cv::Point> corners;
    for (const cv::Point2f& corner : outline)
      corners.emplace_back(cvRound(corner.x), cvRound(corner.y));
    cv::fillConvexPoly(uncovered_part, corners, cv::Scalar(0));
    return;
  }
  // The uncovered pixels: those whose source lies outside the image, or was
  // uncovered already.
  cv::warpPerspective(uncovered, uncovered_part, to_region, region.size(), cv::INTER_NEAREST,
                      cv::BORDER_CONSTANT, cv::Scalar(255));
  cv::dilate(
      uncovered_part, uncovered_part,
      cv::getStructuringElement(cv::MORPH_RECT, {2 * kEdgeMarginPx + 1, 2 * kEdgeMarginPx + 1}));
}

std::string degrees_text(double value_deg) {
  std::ostringstream text;
  text.precision(2);
  text << std::fixed << value_deg << " deg";
  return text.str();
}

}  // namespace

cv::Matx33d rotation_homography(const cv::Matx33d& camera_matrix, const CameraRotation& from,
                                const CameraRotation& to) {
  // A direction d_from in the first camera's axes is ground g = from d_from,
  // and to^T g in the second's: pixel to pixel through K^-1 and K.
  return camera_matrix * to.t() * from * camera_matrix.inv();
}

double turn_between_deg(const CameraRotation& a, const CameraRotation& b) {
  const cv::Matx33d relative = a.t() * b;
  const double cosine = std::clamp(0.5 * (cv::trace(relative) - 1.0), -1.0, 1.0);
  return std::acos(cosine) * 180.0 / std::numbers::pi;
}

WaterOffReference::WaterOffReference(const WaterOffReferenceParams& params,
                                     const cv::Matx33d& camera_matrix, cv::Size frame_size)
    : params_(params), camera_matrix_(camera_matrix), frame_size_(frame_size) {
  params_.frames = std::max(0, params_.frames);
  kept_.resize(static_cast<std::size_t>(params_.frames));
  kept_orientation_.resize(static_cast<std::size_t>(params_.frames), CameraRotation::eye());
  if (!enabled()) note_ = "no water-off reference: [vision.reference] frames is 0";
}

void WaterOffReference::offer(const cv::Mat& frame, const CameraRotation& at_capture) {
  if (!enabled()) return;
  if (frame.size() != frame_size_) {
    throw std::invalid_argument("a water-off frame of " + std::to_string(frame.cols) + "x" +
                                std::to_string(frame.rows) + " where the camera's are " +
                                std::to_string(frame_size_.width) + "x" +
                                std::to_string(frame_size_.height));
  }
  cv::Mat& slot = kept_[static_cast<std::size_t>(kept_next_)];
  if (frame.type() == CV_8UC3) {
    cv::cvtColor(frame, slot, cv::COLOR_BGR2GRAY);
  } else if (frame.type() == CV_8UC1) {
    frame.copyTo(slot);
  } else {
    throw std::invalid_argument("a water-off frame must be 8-bit grey or BGR");
  }
  kept_orientation_[static_cast<std::size_t>(kept_next_)] = at_capture;
  kept_next_ = (kept_next_ + 1) % params_.frames;
  kept_count_ = std::min(kept_count_ + 1, params_.frames);
}

int WaterOffReference::still_frames() const {
  if (kept_count_ == 0) return 0;
  const int newest = (kept_next_ + params_.frames - 1) % params_.frames;
  const CameraRotation& at = kept_orientation_[static_cast<std::size_t>(newest)];
  int still = 0;
  for (int k = 0; k < kept_count_; ++k) {
    const int slot = (newest - k + params_.frames) % params_.frames;
    if (turn_between_deg(kept_orientation_[static_cast<std::size_t>(slot)], at) >
        params_.still_deg) {
      break;
    }
    ++still;
  }
  return still;
}

bool WaterOffReference::freeze() {
  turned_valid_ = false;
  if (!enabled()) return false;
  if (kept_count_ == 0) {
    forget("no water-off frame was kept before the valve opened");
    return false;
  }
  const int newest = (kept_next_ + params_.frames - 1) % params_.frames;
  orientation_ = kept_orientation_[static_cast<std::size_t>(newest)];
  std::vector<cv::Mat> views;
  reference_uncovered_ = cv::Mat::zeros(frame_size_, CV_8UC1);
  cv::Mat turned;
  cv::Mat turned_uncovered;
  for (int k = 0; k < kept_count_; ++k) {
    const int slot = (newest - k + params_.frames) % params_.frames;
    const CameraRotation& at = kept_orientation_[static_cast<std::size_t>(slot)];
    const cv::Mat& frame = kept_[static_cast<std::size_t>(slot)];
    const double turn_deg = turn_between_deg(at, orientation_);
    if (turn_deg > params_.max_turn_deg) continue;
    if (turn_deg <= kSameViewDeg) {
      views.push_back(frame.clone());
      continue;
    }
    turn_image(frame, cv::Mat(), rotation_homography(camera_matrix_, at, orientation_),
               cv::Rect({0, 0}, frame_size_), turned, turned_uncovered);
    views.push_back(turned.clone());
    cv::bitwise_or(reference_uncovered_, turned_uncovered, reference_uncovered_);
  }
  per_pixel_median(views, reference_);
  const int uncovered_pixels = cv::countNonZero(reference_uncovered_);
  reference_has_uncovered_ = uncovered_pixels > 0;
  reference_uncovered_share_ = static_cast<double>(uncovered_pixels) / reference_uncovered_.total();
  kept_count_ = 0;
  kept_next_ = 0;
  state_ = ReferenceState::valid;
  note_.clear();
  return true;
}

void WaterOffReference::forget(const std::string& why) {
  kept_count_ = 0;
  kept_next_ = 0;
  reference_.release();
  turned_valid_ = false;
  state_ = ReferenceState::none;
  note_ = why;
}

const cv::Mat* WaterOffReference::view_at(const CameraRotation& now, const cv::Mat** uncovered,
                                          const cv::Rect& region) {
  if (state_ != ReferenceState::valid) return nullptr;
  const double turn_deg = turn_between_deg(orientation_, now);
  if (turn_deg > params_.max_turn_deg) {
    state_ = ReferenceState::dropped;
    note_ = "the view turned " + degrees_text(turn_deg) +
            " since the water-off reference (at most " + degrees_text(params_.max_turn_deg) +
            "): dropped, single-image detection";
    reference_.release();
    turned_valid_ = false;
    return nullptr;
  }
  if (turn_deg <= kSameViewDeg) {
    // The steady aim: the view as at the reference, and no pixel to mask
    // where every kept frame saw the whole view.
    *uncovered = reference_has_uncovered_ ? &reference_uncovered_ : &no_uncovered_;
    return &reference_;
  }
  const cv::Rect frame_rect({0, 0}, frame_size_);
  const cv::Rect wanted = region.empty() ? frame_rect : region & frame_rect;
  if (!turned_valid_ || turn_between_deg(turned_for_, now) > kSameViewDeg ||
      (turned_region_ & wanted) != wanted) {
    const cv::Matx33d homography = rotation_homography(camera_matrix_, orientation_, now);
    // Of the whole frame, not only the region: whether the reference still
    // serves this view does not depend on where the water is looked for.
    const double covered = covered_share(frame_size_, homography) - reference_uncovered_share_;
    if (covered < params_.min_overlap) {
      state_ = ReferenceState::dropped;
      std::ostringstream why;
      why.precision(2);
      why << "the view turned " << degrees_text(turn_deg) << ": the water-off reference covers "
          << covered << " of the frame (at least " << params_.min_overlap
          << "): dropped, single-image detection";
      note_ = why.str();
      reference_.release();
      turned_valid_ = false;
      return nullptr;
    }
    turn_image(reference_, reference_has_uncovered_ ? reference_uncovered_ : cv::Mat(), homography,
               wanted, turned_, turned_uncovered_);
    turned_for_ = now;
    turned_region_ = wanted;
    turned_valid_ = true;
  }
  *uncovered = &turned_uncovered_;
  return &turned_;
}

}  // namespace firetrack::vision
