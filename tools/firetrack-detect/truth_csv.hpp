#pragma once
// The truth of a video's landing points, for scoring footage
// (firetrack-detect jet --video FILE --truth CSV, docs/vision.md):
//
//   frame,u,v          an optional header
//   # a comment
//   12,640.5,300       frame 12 (counted from 0): the landing at (u, v) px
//   40,out,out         frame 40: the jet leaves the frame, no landing in view
//
// Frames not listed are not scored.

#include <map>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace firetrack::tools {

struct TruthLanding {
  bool in_view = true;
  cv::Point2d landing_px;
};

// A bad file or line: what() names the file and line ("truth.csv:3: ...").
class TruthCsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// By frame index. Throws TruthCsvError.
std::map<int, TruthLanding> read_truth_csv(const std::string& path);

// What the detector reported for one frame, for scoring.
struct ReportedLanding {
  bool judged = false;  // not a reference frame
  bool in_view = false;
  bool out_of_view = false;
  cv::Point2d landing_px;
};

struct LandingScore {
  int in_view_frames = 0;                 // truth in view, judged
  int found = 0;                          // of those, a landing reported
  std::vector<double> errors_px;          // per found landing
  int out_of_view_frames = 0;             // truth out of view, judged
  int reported_out_of_view = 0;           // of those, reported out of view
  int landings_reported_out_of_view = 0;  // of those, a landing reported all the same
  int reference_frames = 0;               // truth given for a frame that went into the reference
};

void add_to_score(const TruthLanding& truth, const ReportedLanding& reported, LandingScore& score);

// The error at share (0.5 median, 0.9 p90) by nearest rank; nullopt when none.
std::optional<double> error_quantile(std::vector<double> errors_px, double share);

}  // namespace firetrack::tools
