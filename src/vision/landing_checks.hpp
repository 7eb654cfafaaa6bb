#pragma once
// The splash's checks (docs/vision.md, step 12), and the choice among the
// candidates along the walk. Internal to the landing detector.

#include <algorithm>
#include <opencv2/core.hpp>

#include "firetrack/vision/landing_detector.hpp"
#include "landing_line.hpp"
#include "landing_path.hpp"
#include "landing_splash.hpp"

namespace firetrack::vision::detail {

// How far a point lies inside the frame (negative outside).
double distance_inside(const cv::Point2d& point, cv::Size frame_size);

// What a located splash's checks give, each scored 1 when passed with a
// comfortable margin, 0.5 exactly at its limit and 0 when failed by as
// much again.
struct SplashScores {
  double shape = 0.0;          // the least of the checks on the splash itself
  double ends = 0.0;           // the water ends there
  double stream_beyond = 0.0;  // the share of the steps beyond that hold a narrow run of droplets
  double confidence() const { return std::min(shape, ends); }
};

// Everything the checks compare a splash with.
struct SplashCheckContext {
  const WalkResult& walk;
  const WalkBuffers& walk_buffers;
  const WalkSettings& walk_settings;
  const SplashSettings& splash_settings;
  const CoherentJet& jet;
  const LandingDetectorParams& params;
  cv::Size frame_size;
};

// A centre that left its own candidate's run (by more than half a radius)
// was drawn to water further on, which is a later candidate's to judge.
bool stays_in_its_run(const SplashFinding& splash, const SplashCandidate& candidate);

// The checks on a located splash: its size, its cover of mist and spray,
// the stream reaching it, its centre settled on the path and whole in the
// frame, and the water ending there.
SplashScores score_splash(const SplashFinding& splash, const SplashCheckContext& context);

struct SplashChoice {
  SplashFinding best;        // the best candidate's splash, where one was located
  double confidence = -1.0;  // the best's; below 0 where none was located
  bool ambiguous = false;    // a splash, but water goes on beyond it that is not the stream
};

// The splash: the first candidate along the walk (buffers.candidates)
// whose confidence reaches min_confidence; the search stops without one
// at an ambiguous splash.
void choose_splash(const cv::Mat& frame, const cv::Mat& grey, const JetPath& path,
                   const SplashCheckContext& context, SplashBuffers& buffers, SplashChoice& choice);

}  // namespace firetrack::vision::detail
