// firetrack-synthetic-examples: writes a handful of example synthetic frames
// (PNG) into a folder, for the docs.
//
// Usage: firetrack-synthetic-examples OUTPUT_FOLDER
// Exit status: 0 done, 1 a file could not be written, 2 bad arguments.

#include <exception>
#include <filesystem>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "firetrack/synthetic/synthetic_frames.hpp"

namespace {

namespace fs = std::filesystem;
using firetrack::synthetic::Distractor;
using firetrack::synthetic::DistractorKind;
using firetrack::synthetic::Flame;
using firetrack::synthetic::IrScene;
using firetrack::synthetic::VisibleScene;

constexpr std::uint64_t kSeed = 2024;

std::vector<Distractor> street_distractors() {
  return {{DistractorKind::sun_glare, {180.0, 560.0}, 160.0},
          {DistractorKind::white_shirt, {330.0, 300.0}, 150.0},
          {DistractorKind::car, {1040.0, 190.0}, 260.0},
          {DistractorKind::puddle, {900.0, 600.0}, 200.0},
          {DistractorKind::hot_object, {1120.0, 470.0}, 60.0}};
}

std::vector<Flame> fires() {
  Flame big;
  big.base_centre_px = {640.0, 420.0};
  big.width_px = 90.0;
  big.height_px = 130.0;
  big.flicker = 0.6;
  Flame small;
  small.base_centre_px = {520.0, 250.0};
  small.width_px = 26.0;
  small.height_px = 36.0;
  small.peak_intensity = 225.0;
  small.flicker = 0.4;
  return {big, small};
}

IrScene ir_scene() {
  IrScene scene;
  scene.flames = fires();
  scene.distractors = street_distractors();
  scene.imaging.noise_sigma = 2.0;
  return scene;
}

VisibleScene visible_scene() {
  VisibleScene scene;
  scene.jet.nozzle_px = {600.0, 719.0};
  scene.jet.landing_px = {700.0, 300.0};
  scene.jet.bend_px = 25.0;
  scene.jet.width_px = 9.0;
  scene.jet.splash_radius_px = 30.0;
  scene.distractors = street_distractors();
  Flame fire;
  fire.base_centre_px = {760.0, 330.0};
  fire.width_px = 60.0;
  fire.height_px = 80.0;
  fire.flicker = 0.6;
  scene.flames = {fire};
  scene.imaging.noise_sigma = 3.0;
  return scene;
}

// The big flame over six consecutive frames, side by side.
cv::Mat flicker_strip() {
  IrScene scene;
  scene.size = {400, 300};
  Flame flame;
  flame.base_centre_px = {200.0, 250.0};
  flame.width_px = 90.0;
  flame.height_px = 140.0;
  flame.flicker = 0.8;
  scene.flames = {flame};
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 6; ++i) {
    cv::Mat frame = firetrack::synthetic::render_ir_frame(scene, i, kSeed);
    cv::line(frame, {0, 250}, {12, 250}, cv::Scalar(255));  // the base row
    frames.push_back(frame(cv::Rect(80, 40, 240, 240)).clone());
  }
  cv::Mat strip;
  cv::hconcat(frames, strip);
  return strip;
}

bool write(const fs::path& folder, const std::string& name, const cv::Mat& image) {
  const fs::path path = folder / name;
  if (!cv::imwrite(path.string(), image)) {
    std::cerr << "firetrack-synthetic-examples: cannot write " << path << "\n";
    return false;
  }
  std::cout << path.string() << "\n";
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: firetrack-synthetic-examples OUTPUT_FOLDER\n";
    return 2;
  }
  try {
    const fs::path folder(argv[1]);
    fs::create_directories(folder);
    using firetrack::synthetic::render_ir_frame;
    using firetrack::synthetic::render_visible_frame;

    IrScene ir = ir_scene();
    IrScene ir_bad = ir;
    ir_bad.imaging = {8.0, 1.0, 9.0};
    VisibleScene visible = visible_scene();
    VisibleScene visible_bad = visible;
    visible_bad.imaging = {10.0, 1.0, 11.0};
    VisibleScene visible_bright = visible;
    visible_bright.imaging.exposure_gain = 2.3;

    bool ok = true;
    ok &= write(folder, "ir_flames_distractors.png", render_ir_frame(ir, 0, kSeed));
    ok &= write(folder, "ir_noisy_blurred.png", render_ir_frame(ir_bad, 0, kSeed));
    ok &= write(folder, "ir_flicker_sequence.png", flicker_strip());
    ok &= write(folder, "visible_jet_distractors.png", render_visible_frame(visible, 0, kSeed));
    ok &= write(folder, "visible_noisy_blurred.png", render_visible_frame(visible_bad, 0, kSeed));
    ok &= write(folder, "visible_overexposed.png", render_visible_frame(visible_bright, 0, kSeed));
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "firetrack-synthetic-examples: " << e.what() << "\n";
    return 1;
  }
}
