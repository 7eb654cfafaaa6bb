#pragma once
// Flame candidates in one IR-filter frame (paper §2 and §5): with the
// 4.2-4.5 um filter in, a flame is a bright blob on a dim background.
// Grey conversion, a threshold from the frame's own statistics, the paper's
// dilate/erode clean-up, connected components, then filters on area,
// brightness against the background and compactness.

#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "firetrack/vision/frame_quality.hpp"

namespace firetrack::vision {

struct FlameDetectorParams {
  // Work on a copy reduced by this factor (1, 2 or 4) to find the blobs;
  // each blob is then measured at full resolution.
  int reduction = 2;
  // Threshold = median + threshold_sigmas * robust sigma, but never below
  // min_threshold_grey nor above max_threshold_grey.
  double threshold_sigmas = 8.0;
  int min_threshold_grey = 60;
  int max_threshold_grey = 200;
  // Candidate filters. Areas are for a 1280x720 frame and scale with the
  // frame's pixel count.
  double min_area_px_at_720p = 12.0;
  double max_area_fraction = 0.25;
  int min_peak_grey = 70;
  // The blob's mean over the background's median, in grey levels.
  double min_mean_contrast_grey = 50.0;
  // Share of the bounding box the blob fills, and the limits of its
  // width-to-height ratio: flames are compact, neither lines nor rings.
  double min_fill_ratio = 0.25;
  double min_aspect_ratio = 0.15;
  double max_aspect_ratio = 4.0;
  // Rows at the bottom of the blob averaged for its base centre, as a share
  // of its height (at least 2 rows).
  double base_band_fraction = 0.12;
  FrameQualityLimits quality;
};

// Which way is down in the image at a pixel: the way a vertical line
// through the ground point seen there runs toward the ground, i.e. toward
// the image of the point straight below the camera. A flame rises the other
// way, so its base is the blob's end on this side. Seen at a slant that is
// about the image's down; looking straight down, it points at the nadir's
// image point, and a flame stands out radially from it.
class ImageDown {
 public:
  virtual ~ImageDown() = default;
  // nullopt where it is not known there (the blob is then measured along
  // the image's columns).
  virtual std::optional<cv::Point2d> at(const cv::Point2d& pixel_px) const = 0;
};

struct FlameCandidate {
  // The centre of the flame's base, where it meets the ground (its extent
  // farthest down, to a fraction of a pixel): the point the paper localises.
  cv::Point2d bottom_px;
  // The base's width, edge to edge, at the widest row of its band (the
  // box's width includes a flame leaning across the view).
  double base_width_px = 0.0;
  // The blob's rows across the down direction, from its end farthest down
  // up (at most kMaxBaseRows, fewer for a shorter blob), each's two edges at
  // the measuring level to a fraction of a pixel: the outline of the base,
  // where the flame meets the ground. With the image's own down, rows of
  // the image, left edge first.
  static constexpr int kMaxBaseRows = 32;
  struct Row {
    cv::Point2d left_px;
    cv::Point2d right_px;
  };
  std::array<Row, kMaxBaseRows> base_rows{};
  int base_row_count = 0;
  int base_band_rows = 0;  // of those, the base band's (base_band_fraction of the height)
  cv::Point2d centroid_px;
  cv::Rect bbox_px;
  double area_px = 0.0;
  double peak_intensity = 0.0;
  double mean_intensity = 0.0;
  // The blob's radiance over the background, summed over its box and a
  // margin about it (grey levels x pixels): what a flame's pulsing changes,
  // little moved by where a threshold cuts its edge.
  double radiant_sum = 0.0;
  double confidence = 0.0;  // 0..1
};

struct FlameDetection {
  FrameVerdict verdict = FrameVerdict::invalid;
  double background_grey = 0.0;
  double threshold_grey = 0.0;
  std::vector<FlameCandidate> candidates;  // largest first
};

// Holds its working buffers, so that steady-state detection allocates
// nothing once the frame size is stable. Not thread-safe: one per thread.
class FlameDetector {
 public:
  explicit FlameDetector(const FlameDetectorParams& params = {});

  // frame: CV_8UC1 or CV_8UC3 (BGR). `detection` is overwritten (its
  // vector's capacity is reused). down: which way is down in this frame
  // (from the camera's pose at capture); without it, the image's down.
  void detect(const cv::Mat& frame, FlameDetection& detection, const ImageDown* down = nullptr);

  const FlameDetectorParams& params() const { return params_; }

 private:
  void measure_blob(const cv::Mat& grey, const cv::Rect& reduced_bbox, double threshold,
                    double background, const ImageDown* down, FlameCandidate& candidate);
  void measure_upright(const cv::Mat& grey, const cv::Rect& roi, double level,
                       const cv::Point2d& down, FlameCandidate& candidate);

  FlameDetectorParams params_;
  cv::Mat grey_;
  cv::Mat reduced_;
  cv::Mat brightest_;
  cv::Mat binary_;
  cv::Mat cleaned_;
  cv::Mat labels_;
  cv::Mat stats_;
  cv::Mat centroids_;
  cv::Mat scratch_;
  cv::Mat upright_;  // a blob resampled with the down direction along its columns
  GreyStatistics statistics_;
};

}  // namespace firetrack::vision
