#pragma once
// firetrack-detect evaluate: the landing detector on frames drawn by the
// simulator's renderer from the world's own jet (sim::render_still_jet_frame),
// each with its own draw of light, range, wind, ground and camera chain, and
// its truth; scored as the issue asks (docs/vision.md, "Figures").

#include <cstdint>
#include <string>

namespace firetrack::tools {

struct EvaluateOptions {
  int frames = 300;
  std::uint64_t seed = 1;
  int width_px = 1280;
  int height_px = 720;
  bool json = false;
  // Water-off frames drawn before each frame and kept as the controller
  // keeps them ([vision.reference] frames), the frame then also judged by
  // change against them; 0: the single image only.
  int reference_frames = 5;
  std::string save_folder;  // empty: keep no frames
};

// Prints the score (text, or one JSON object); returns the exit status.
int run_evaluate(const EvaluateOptions& options);

}  // namespace firetrack::tools
