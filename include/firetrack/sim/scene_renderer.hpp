#pragma once
// Renders what the simulated camera sees, from the world's truth: the
// textured ground with its distractors, the fires, and the water jet drawn
// by projecting its 3-D ballistic trajectory through the true camera.
//
// IR-filter frames (4.2-4.5 um): flames bright and flickering, background
// dim, weak sun reflections, hot objects bright but steady. Visible frames:
// daylight ground texture, distractors, orange flames, and the jet brighter
// than the ground and colour-consistent, breaking into droplets as it falls
// and ending in a splash circle. No cue that only a simulator has.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "firetrack/geometry/kinematics.hpp"
#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/true_camera.hpp"

namespace firetrack::sim {

struct RenderedFire {
  Eigen::Vector2d ground_m = Eigen::Vector2d::Zero();  // centre of the pan
  double diameter_m = 0.5;
  double flame_height_m = 1.0;  // at full intensity
  double intensity = 1.0;       // 0 (out) .. 1 (fully burning); scales height and brightness
  std::uint32_t index = 0;      // stable per fire: drives its own flicker
  // The wind at the fire: its flames lean downwind (IR frames).
  Eigen::Vector2d wind_mps = Eigen::Vector2d::Zero();
  // Embers glowing where it burnt, once out (intensity 0): their in-band
  // radiance now as a share of the flame's core, 0 for none (IR frames).
  double residue_glow = 0.0;
  double burnt_diameter_m = 0.0;  // the residue's extent
};

// The water on the ground, in ground cells: how wet each is, 0 dry to 1
// soaked (it darkens the ground there, docs/simulator.md).
struct RenderedWetGround {
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  // the centre of cell (row 0, column 0)
  double cell_m = 0.25;
  cv::Mat wetness;  // CV_32F, rows along y, columns along x; empty: dry everywhere
};

// One puff of the plume of steam and smoke that rises where water falls on
// flames: a soft ball of radius_m whose optical depth through its centre
// (for visible light) is optical_depth.
struct RenderedSteamPuff {
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  double radius_m = 0.5;
  double optical_depth = 0.0;
  double smoke_share = 0.0;  // of its extinction: grey smoke, the rest white condensed steam
};

struct RenderedJet {
  bool present = false;  // water in the air this frame
  // The jet's centreline in the world frame (x, y on the ground, z up), m,
  // from the outlet to the landing point, densely sampled (a few cm apart
  // near the outlet is not needed; tens of points overall are enough).
  std::vector<Eigen::Vector3d> trajectory_m;
  double outlet_diameter_m = 0.04;
  // Share of the length after which the jet breaks into droplets.
  double breakup_fraction = 0.7;
  Eigen::Vector2d landing_m = Eigen::Vector2d::Zero();
  double splash_radius_m = 1.0;
  // The footprint the droplets make about landing_m: standard deviations
  // along the range (along_unit, from the robot's foot outward) and across
  // it; and the wind the spray drifts in, m/s.
  Eigen::Vector2d footprint_along_unit = Eigen::Vector2d::UnitX();
  double footprint_along_m = 0.0;
  double footprint_across_m = 0.0;
  Eigen::Vector2d wind_mps = Eigen::Vector2d::Zero();
  // What the water leaves, drawn whether or not water is in the air: the
  // ground it has wetted, and the steam and smoke rising off the flames it
  // falls on.
  RenderedWetGround wet_ground;
  std::vector<RenderedSteamPuff> steam;
};

// The true camera this frame: its lens and where it is.
struct RenderedView {
  const TrueCamera* camera = nullptr;  // the true robot and camera
  geometry::JointAngles joints;        // true joint angles at exposure
  // How fast they turn during the exposure, degrees per second (the camera
  // chain's motion blur and rolling shutter).
  double theta1_speed_dps = 0.0;
  double theta2_speed_dps = 0.0;
  bool illuminator_on = false;  // the IR illuminator's line at its active level
};

// The sun over the scene (visible frames): where it stands and how strong
// its direct light is against the sky's diffuse light (0: overcast).
struct Sunlight {
  double azimuth_deg = 135.0;  // where it stands, counter-clockwise from the ground's x axis
  double elevation_deg = 40.0;
  double direct_share = 0.0;  // 0 .. 1
};

// What the camera does to the light after the lens (visible frames):
// automatic exposure, the exposure's motion blur while the joints turn, a
// rolling shutter, and MJPEG compression. Off by default.
struct CameraChain {
  bool auto_exposure = false;
  double exposure_ms = 0.0;  // smear while the joints turn; 0: none
  double row_time_us = 0.0;  // each row read this much after the one above; 0: global shutter
  int jpeg_quality = 0;      // 1 .. 100: each frame through JPEG at it; 0: none
};

struct RenderSettings {
  cv::Size size{640, 360};
  double noise_sigma = 2.0;
  double visible_ground_level = 95.0;  // mean grey of the ground in daylight
  double ir_background_level = 18.0;
  std::uint64_t seed = 1;
  Sunlight sun;
  CameraChain chain;
  // The splash from the water's footprint (wet ground, spray thrown
  // forward, mist downwind); false: the wetted circle's disc of spray, the
  // simulator's default until the hil label passes with it: with it and
  // wet_ground on, HilReach's two tests and HilLandingReference failed
  // (docs/simulator.md).
  bool footprint_splash = false;
  // The plume of steam and smoke over flames the water falls on
  // (RenderedJet::steam); off in the simulator's default until the landing
  // detector copes with it: with it drawn, hil_test's paper_45_45 final
  // landing error went from 0.31 to 0.77 m (docs/simulator.md).
  bool steam_plume = false;
  // The simulator's ground darkened from the world's wet map (what the
  // water has left, RenderedJet::wet_ground, which the world fills only
  // with this on); off in the simulator's default until the hil label
  // passes with it (docs/simulator.md).
  bool wet_ground = false;
  // The visible frames' light (src/sim/render/scene_light.hpp): by day as
  // drawn; at dusk and night darker and noisier, lit by the fires and the
  // illuminator within its range.
  SceneLight light = SceneLight::day;
  double illuminator_range_m = 80.0;
  // The frames' rate: frame_index / frame_rate_hz is the time the flames
  // and the flickering distractors are drawn at (IR frames).
  double frame_rate_hz = 25.0;
};

class SceneRenderer {
 public:
  // The ground texture and distractors are fixed per incident.
  SceneRenderer(const RenderSettings& settings, std::vector<ScenarioDistractor> distractors);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // frame_index drives flicker, droplets and noise; out is reused
  // (CV_8UC3 BGR for visible, CV_8UC1 for IR).
  void render_visible(const RenderedView& view, const std::vector<RenderedFire>& fires,
                      const RenderedJet& jet, std::uint64_t frame_index, cv::Mat& out);
  void render_ir(const RenderedView& view, const std::vector<RenderedFire>& fires,
                 std::uint64_t frame_index, cv::Mat& out);
  // A frame exposed while the filter moved: a mix of both renderings,
  // smeared, that no detector should trust. progress 0 is the IR filter
  // fully in (the IR rendering), 1 fully out (the visible one); CV_8UC3.
  void render_filter_moving(const RenderedView& view, const std::vector<RenderedFire>& fires,
                            const RenderedJet& jet, std::uint64_t frame_index, double progress,
                            cv::Mat& out);

  // A new scene (its ground, light, chain and distractors) for the same
  // lens: the lens's rays, the costliest part to build, are kept.
  void set_scene(const RenderSettings& settings, std::vector<ScenarioDistractor> distractors);

  const RenderSettings& settings() const { return settings_; }

 private:
  struct Impl;
  RenderSettings settings_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace firetrack::sim
