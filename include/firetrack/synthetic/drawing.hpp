#pragma once
// What synthetic frames are drawn with: seeded random streams, smooth
// noise, sub-pixel rasterising into small masks, compositing onto 8-bit
// frames, the flame's shape, and the sensor effects. The frame generator
// (synthetic_frames.hpp) and the simulator's renderer (src/sim/render)
// both draw with it.

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "firetrack/synthetic/synthetic_frames.hpp"

namespace firetrack::synthetic::drawing {

// ---- Random streams (random.cpp) ----

// Independent streams, so that adding draws to one never shifts another.
enum class Stream : std::uint64_t {
  ir_background = 1,
  visible_ground,
  flame_static,  // a flame's own irregularity: seed and flame index only
  flame_frame,   // its per-frame jitter: seed, flame index and frame
  distractor,    // seed and distractor index: steady
  jet_frame,     // droplets and spray: seed and frame
  sensor_noise,  // seed and frame
};

// A cv::RNG (a fixed, platform-independent generator) seeded from a hash of
// the arguments.
cv::RNG make_rng(std::uint64_t seed, Stream stream, std::uint64_t a = 0, std::uint64_t b = 0);

// A fixed table of standard-normal samples; windows of it at random offsets
// serve as per-pixel noise (cv::randn over a whole frame costs ~25 ms).
const std::vector<float>& unit_normal_table();

// Smooth random field of roughly unit standard deviation whose features are
// about cell_px across (CV_32F, `size`).
cv::Mat smooth_noise(cv::Size size, double cell_px, cv::RNG& rng);

// A fine-grain field: independent unit-normal samples per pixel (CV_32F).
cv::Mat grain_noise(cv::Size size, cv::RNG& rng);

// ---- Rasterising and compositing (raster.cpp) ----

// The pixels of `want` inside an image of `size` (possibly empty).
cv::Rect clip_roi(cv::Size size, const cv::Rect2d& want);

// A small canvas covering `roi` of the image, drawn in image coordinates
// with sub-pixel precision and anti-aliased edges (which blend with what is
// already drawn). A CV_8U canvas holds a coverage mask 0..255; a CV_8UC3 one
// a sprite's colours (BGR).
class Canvas {
 public:
  explicit Canvas(const cv::Rect& roi, int type = CV_8U, cv::Scalar fill = cv::Scalar::all(0));
  void polygon(const std::vector<cv::Point2d>& points, cv::Scalar value = cv::Scalar::all(255));
  void ellipse(cv::Point2d centre, cv::Size2d half_axes, double angle_deg,
               cv::Scalar value = cv::Scalar::all(255));
  void circle(cv::Point2d centre, double radius, cv::Scalar value = cv::Scalar::all(255));
  // A straight stroke with round caps.
  void line(cv::Point2d a, cv::Point2d b, double thickness,
            cv::Scalar value = cv::Scalar::all(255));
  // A single-channel canvas as a 0..1 float field, softened by a
  // Gaussian-like blur of `sigma_px` (0 for none).
  cv::Mat field(double sigma_px) const;
  const cv::Rect& roi() const { return roi_; }
  const cv::Mat& image() const { return image_; }

 private:
  cv::Point to_fixed(cv::Point2d p) const;
  cv::Rect roi_;
  cv::Mat image_;
};

// Blurs a float field in place with two box passes approximating a Gaussian.
void soften(cv::Mat& field, double sigma_px);

// IR: adds amplitude * field to the grey frame over roi (saturating).
void add_grey(cv::Mat& frame, const cv::Rect& roi, const cv::Mat& field, float amplitude);

// Visible: frame = frame * (1 - a) + colour * a over roi, a = alpha * opacity
// clamped to 0..1. colour is BGR 0..255.
void blend_colour(cv::Mat& frame, const cv::Rect& roi, const cv::Mat& alpha, cv::Vec3f colour,
                  float opacity = 1.0F);

// Visible: composites a CV_8UC3 sprite over roi by a 0..1 alpha field. The
// sprite is premultiplied (drawn anti-aliased on black, like its alpha), so
// frame = frame * (1 - alpha) + sprite.
void blend_sprite(cv::Mat& frame, const cv::Rect& roi, const cv::Mat& sprite, const cv::Mat& alpha);

// As blend_colour, with the colour varying from `outer` (mix 0) to `inner`
// (mix 1) by a second field over the same roi.
void blend_two_colours(cv::Mat& frame, const cv::Rect& roi, const cv::Mat& alpha,
                       const cv::Mat& mix, cv::Vec3f outer, cv::Vec3f inner);

// ---- Flames (flame_shape.cpp) ----

// One frame's rendering of a flame as fields over `roi`: `intensity` is 0..1
// (1 = the core at peak_intensity; the soft glow outside the body falls off
// from about 0.3), `core` the inner hot zone for colouring.
struct FlameFields {
  cv::Rect roi;
  cv::Mat intensity;  // CV_32F over roi
  cv::Mat core;       // CV_32F over roi
  double height_px = 0.0;
  double brightness = 1.0;  // this frame's brightness factor, about 1
  cv::Rect bbox_px;         // intensity >= 0.5, image coordinates
};

FlameFields render_flame(const Flame& flame, cv::Size image, std::size_t flame_index,
                         int frame_index, std::uint64_t seed);

// ---- Hot bodies in the IR band (ir_bodies.cpp) ----

// A disc of hot gas or glowing matter in the image: its level is a share
// (0..1) of the amplitude it is drawn with.
struct ImageDisc {
  cv::Point2d centre_px;
  double radius_px = 1.0;
  double level = 1.0;
};

// Discs and one polygon (the burning bed; may be empty), the brightest
// wins where they overlap (an optically thick gas does not add up),
// rasterised with their true pixel coverage: drawn up to 4 times finer and
// averaged back, so that a body smaller than a pixel fills it only in part;
// then blurred by the optics' spread (Gaussian, psf_sigma_px).
struct IrBodyField {
  cv::Rect roi;
  cv::Mat intensity;  // CV_32F over roi, 0..1
};
IrBodyField rasterise_ir_body(cv::Size image, const std::vector<cv::Point2d>& polygon_px,
                              double polygon_level, const std::vector<ImageDisc>& discs,
                              double psf_sigma_px);

// ---- Frames (ir_rendering.cpp, visible_rendering.cpp, visible_distractors.cpp, jet.cpp) ----

// The steady backgrounds, cached per thread for the last few seeds.
cv::Mat ir_background(cv::Size size, double level, std::uint64_t seed);
cv::Mat visible_ground(cv::Size size, double level, std::uint64_t seed);

// The pixels a distractor of this kind and size may touch, soft edges and
// shadows included, around its centre (both renderings).
cv::Rect distractor_roi(cv::Size image, const Distractor& distractor);

// A sun-glare patch's coverage over roi: the same soft, irregular shape in
// both renderings (it draws from rng in a fixed order).
Canvas sun_glare_shape(const cv::Rect& roi, cv::Point2d centre, double size_px, cv::RNG& rng);

void draw_ir_distractor(cv::Mat& frame, const Distractor& distractor, std::size_t index,
                        std::uint64_t seed, double background_level);
void draw_visible_distractor(cv::Mat& frame, const Distractor& distractor, std::size_t index,
                             std::uint64_t seed);
void draw_visible_flame(cv::Mat& frame, const Flame& flame, const FlameFields& fields);
void draw_jet(cv::Mat& frame, const Jet& jet, int frame_index, std::uint64_t seed,
              std::vector<cv::Point2d>* centreline);

// ---- Sensor (imaging.cpp) ----

// Motion blur, then exposure gain and additive noise, clipped to 0..255.
void apply_imaging(cv::Mat& frame, const Imaging& imaging, int frame_index, std::uint64_t seed);

}  // namespace firetrack::synthetic::drawing
