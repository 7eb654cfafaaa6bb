#pragma once
// firetrack-detect flames: the flame detector, its tracker and the
// flame-base estimate on IR-filter sequences drawn by the simulator's
// renderer (3-D flames leaning in the wind, flickering at their puffing
// frequency, dimmed with range; exhausts, water glints, cooling embers),
// each its own world, scored against the world's truth (docs/vision.md,
// "Flames").

#include <cstdint>
#include <string>

namespace firetrack::tools {

struct FlameEvaluateOptions {
  int sequences = 300;
  int frames = 25;  // per sequence, at 25 frames per second
  std::uint64_t seed = 1;
  int width_px = 1280;
  int height_px = 720;
  bool json = false;
  std::string save_folder;  // empty: keep no frames; else each sequence's last frame
};

// Prints the score (text, or one JSON object); returns the exit status.
int run_flame_evaluate(const FlameEvaluateOptions& options);

}  // namespace firetrack::tools
