#pragma once
// Pictures of one simulated incident for a person to look at
// (firetrack-sim --record DIR): a top-down plot of the fires and where the
// water landed over time, and camera frames at the moments that matter,
// annotated with the truth and with what the controller saw.

#include <Eigen/Core>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace firetrack::harness {

// One moment of the incident, as the top-down plot draws it.
struct PictureSample {
  double t_s = 0.0;  // from the alarm
  std::optional<Eigen::Vector2d> landing_truth_m;
  double splash_radius_m = 0.0;
  std::optional<Eigen::Vector2d> landing_seen_m;  // the controller's last landing point
};

struct PictureFire {
  Eigen::Vector2d truth_m = Eigen::Vector2d::Zero();
  double diameter_m = 0.5;
  std::optional<Eigen::Vector2d> estimate_m;
  bool burning_at_end = false;
};

// What to draw on a camera frame, in its pixels.
struct FrameMarks {
  struct Circle {
    cv::Point2d centre_px;
    double radius_px = 0.0;
  };
  std::vector<Circle> fires_truth;          // the pans, true positions
  std::optional<Circle> landing_truth;      // where the water lands, with its splash
  std::vector<cv::Rect> flames_seen;        // the flame detector's candidates
  std::vector<cv::Point2d> jet_seen;        // the jet's trace
  std::optional<cv::Point2d> landing_seen;  // the landing detector's point
  std::optional<cv::Point2d> nozzle_expected;
};

class IncidentPictures {
 public:
  // Creates the folder; throws std::runtime_error naming it where it cannot.
  explicit IncidentPictures(std::filesystem::path dir);

  void add_sample(const PictureSample& sample);

  // Writes `name`.png: the frame enlarged, annotated, with a caption.
  void save_frame(const std::string& name, const std::string& caption, const cv::Mat& frame,
                  const FrameMarks& marks);

  // Writes topdown.png; `title` heads it. Returns every file written, in
  // the order written.
  std::vector<std::filesystem::path> finish(const std::vector<PictureFire>& fires,
                                            const std::string& title);

 private:
  void write_png(const std::filesystem::path& path, const cv::Mat& image);

  std::filesystem::path dir_;
  std::vector<PictureSample> samples_;
  std::vector<std::filesystem::path> written_;
};

}  // namespace firetrack::harness
