#pragma once
// Synthetic camera frames with known truth, for testing and benchmarking the
// detectors without a camera: IR-filter frames (4.2-4.5 um narrow band:
// flames bright, nearly everything else dim) and visible frames (a textured
// ground in daylight, the water jet, distractors).
//
// Rendering follows the physics the detectors rely on, never a cue only a
// generator has: flames are bright, irregular and flicker from frame to
// frame; the jet is brighter than the ground, colour-consistent, thins and
// breaks into droplets toward its end and ends in a splash; distractors look
// like what they are (a sunlit puddle is bright in the visible band and
// faint in the IR band; a hot object is bright in the IR band but steady).

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace firetrack::synthetic {

enum class DistractorKind {
  sun_glare,    // a bright patch of sunlit ground / reflection
  white_shirt,  // a person in a white shirt (upright blob with a head)
  car,          // a car body with bright windscreen glints
  puddle,       // a flat puddle with specular highlights
  hot_object,   // IR-bright but steady, compact (an engine, a heater)
};

struct Distractor {
  DistractorKind kind = DistractorKind::sun_glare;
  cv::Point2d centre_px;
  double size_px = 40.0;  // the object's larger extent in the image
};

struct Flame {
  // The centre of the flame's base: the point the controller localises.
  cv::Point2d base_centre_px;
  double width_px = 30.0;         // at the base
  double height_px = 40.0;        // base to tip, at rest
  double peak_intensity = 240.0;  // grey level of the core in an IR frame, 0..255
  double flicker = 0.3;  // 0: steady; 1: strong frame-to-frame variation of height and brightness
  // A fire's physics (flame_physics.hpp), where given. diameter_m > 0: the
  // height, brightness and sway pulse at the puffing frequency 1.5/sqrt(D) Hz
  // and its multiples, frame_index / frame_rate_hz being the time (0: the
  // frame-to-frame flicker of incommensurate sines).
  double diameter_m = 0.0;
  double frame_rate_hz = 25.0;
  // The flame's lean in the image from the wind, degrees from upright,
  // positive to the right (flame_tilt_rad gives it for a wind across the view).
  double lean_deg = 0.0;
  // The range to the camera, m: the band's transmittance dims the flame in
  // IR frames (0: not applied).
  double range_m = 0.0;
};

// Sensor and optics effects applied to a whole frame.
struct Imaging {
  double noise_sigma = 0.0;     // additive Gaussian noise, grey levels
  double exposure_gain = 1.0;   // <1 under-exposed, >1 over-exposed (clipped at 255)
  double motion_blur_px = 0.0;  // horizontal motion blur length, 0 for none
};

struct IrScene {
  cv::Size size{1280, 720};
  double background_level = 18.0;  // mean grey of the dim IR background
  std::vector<Flame> flames;
  std::vector<Distractor> distractors;
  Imaging imaging;
};

struct FlameTruth {
  cv::Point2d base_centre_px;  // as rendered in this frame
  cv::Rect bbox_px;            // the flame's extent in this frame
  double height_px = 0.0;      // this frame's height (it flickers)
};

struct IrFrameTruth {
  std::vector<FlameTruth> flames;  // one per scene flame, in the same order
};

struct Jet {
  cv::Point2d nozzle_px;          // where the jet enters the image
  cv::Point2d landing_px;         // where it meets the ground (truth)
  double bend_px = 0.0;           // sideways bow at mid-length (wind), signed, pixels
  double width_px = 6.0;          // at the nozzle; it thins toward the end
  double brightness = 215.0;      // grey level of the jet's core
  double breakup_fraction = 0.7;  // share of the length after which it breaks into droplets
  double splash_radius_px = 18.0;
};

struct VisibleScene {
  cv::Size size{1280, 720};
  bool has_jet = true;
  Jet jet;
  std::vector<Distractor> distractors;
  // Burning fires as seen without the filter: orange, bright, not water-coloured.
  std::vector<Flame> flames;
  Imaging imaging;
  double ground_level = 95.0;  // mean grey of the textured ground
};

struct VisibleFrameTruth {
  bool has_jet = false;
  cv::Point2d landing_px;
  std::vector<cv::Point2d> jet_centreline_px;  // sampled from nozzle to landing
};

// Deterministic: the same scene, frame_index and seed give the same image.
// frame_index drives flicker; the seed drives noise and texture. Frames are
// 8-bit: IR frames single-channel (CV_8UC1), visible frames BGR (CV_8UC3).
cv::Mat render_ir_frame(const IrScene& scene, int frame_index, std::uint64_t seed,
                        IrFrameTruth* truth = nullptr);
cv::Mat render_visible_frame(const VisibleScene& scene, int frame_index, std::uint64_t seed,
                             VisibleFrameTruth* truth = nullptr);

}  // namespace firetrack::synthetic
