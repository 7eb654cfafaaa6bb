#pragma once
// The simulated world: the true robot, camera, water jet and fires, stepped
// on a virtual clock, and the devices through which the controller sees
// and moves it. The controller's configuration is what it believes; the
// scenario is what is true.

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "firetrack/geometry/kinematics.hpp"
#include "firetrack/hal/devices.hpp"
#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/scene_renderer.hpp"
#include "firetrack/sim/sim_devices.hpp"
#include "firetrack/sim/true_camera.hpp"
#include "firetrack/sim/virtual_clock.hpp"

namespace firetrack::sim {
namespace physics {
class Fire;
class SteamPlume;
class WetGround;
struct WaterPhysics;
}  // namespace physics

// How the devices are wired, as the controller's configuration says: the
// world must read the same lines the same way.
struct SimWiring {
  bool alarm_active_high = true;
  bool estop_active_high = false;  // a healthy e-stop circuit reads high
  bool flow_active_high = true;
  bool valve_active_high = true;
  bool pump_active_high = true;
  bool relays_active_high = true;        // fire confirmed, spraying
  bool fault_relay_active_high = false;  // a healthy controller holds it energised
  bool illuminator_active_high = true;
};

// The believed robot with the scenario's installation errors: the true one
// the world's water leaves from.
geometry::RobotGeometry true_geometry(const Scenario& scenario,
                                      const geometry::RobotGeometry& believed);

// The relays' lines as the panel reads them, by the wiring: signalling or not.
struct RelayTruth {
  bool fire_confirmed = false;
  bool spraying = false;
  bool fault = false;
};

struct FireTruth {
  Eigen::Vector2d ground_m = Eigen::Vector2d::Zero();  // its centre
  double diameter_m = 0.5;  // the burning front's: the area it has reached
  bool burning = false;     // some part of it burns
  std::optional<double> out_at_s;
  double intensity = 0.0;  // 1 fully burning, less as water knocks the flames down
  double burning_area_m2 = 0.0;
  // Shares of the area it has reached: getting water at the required rate
  // or more now, and put out.
  double wetted_fraction = 0.0;
  double out_fraction = 0.0;
  // The water falling on its burning parts now, litres per minute, on how
  // much of their area, and where (the centre of that water): what boils
  // off as steam.
  double water_on_flames_lpm = 0.0;
  double wetted_burning_area_m2 = 0.0;
  Eigen::Vector2d water_on_flames_m = Eigen::Vector2d::Zero();
};

struct WaterTruth {
  bool valve_open = false;     // the valve's line: commanded open
  bool pump_on = false;        // the pump's line: commanded on
  double valve_opening = 0.0;  // the valve's stroke: 0 shut .. 1 fully open
  bool flowing = false;        // water leaves the nozzle
  double flow_fraction = 0.0;  // the flow over the full flow at the rated pressure
  double pressure_mpa = 0.0;   // at the nozzle now
  bool flow_switch = false;    // the flow switch reports flow (before wiring)
  bool landing = false;        // water reaches the ground now
  // The flow share it left the nozzle with (low while the pump runs up or
  // the valve strokes), and whether it left with the pump at full speed
  // and the valve fully open: the established jet, not its short start
  // or end.
  double landing_flow_fraction = 0.0;
  double landing_flow_lpm = 0.0;
  bool landing_established = false;
  // Where the water lands: the centroid of the footprint of the latest water
  // to come down, wandering with the jet's turbulence (what the camera
  // sees); and that centroid without the wander (where the aim puts it).
  Eigen::Vector2d landing_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d footprint_centroid_m = Eigen::Vector2d::Zero();
  // The footprint's extent: standard deviations along the range (the unit
  // vector from below the robot toward the landing) and across it.
  Eigen::Vector2d footprint_along_unit = Eigen::Vector2d::UnitX();
  double footprint_along_m = 0.0;
  double footprint_across_m = 0.0;
  // The circle within which a fire counts as wetted (the paper's splash).
  double splash_radius_m = 0.0;
  double flight_time_s = 0.0;                          // of that water, mean over its droplets
  Eigen::Vector2d wind_mps = Eigen::Vector2d::Zero();  // at the robot now
};

struct FaultEvent {
  FaultKind kind;
  double at_s = 0.0;  // when it took effect (a jammed filter: at the first move it stopped)
  std::optional<double> end_s;
  // A filter jammed while it travelled (it stays between positions): how
  // long the move had been under way when it struck.
  std::optional<double> filter_mid_travel_s;
};

// [water] keys that make the world's jet fly as the controller's model
// does (geometry::JetBallistics): a point mass from the outlet, in Newton's
// drag regime, decelerating by drag_per_m |v| v, with no core, no spray,
// no misalignment and no wander. For tests whose point is not the jet; a
// world set so proves nothing about the aim on a real one.
ScenarioWater model_jet_water(double pressure_mpa, double velocity_coefficient, double drag_per_m);

class SimWorld {
 public:
  SimWorld(const Scenario& scenario, const geometry::RobotGeometry& believed_robot,
           const SimWiring& wiring);
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  // The devices, for the controller.
  hal::Devices& devices() { return *devices_; }

  // Steps the physics up to `t_s` seconds of simulated time.
  void advance_to(double t_s);
  double now_s() const { return now_s_; }

  const std::vector<FireTruth>& fires() const { return fires_; }
  const WaterTruth& water() const { return water_; }
  const std::vector<FaultEvent>& faults() const { return fault_events_; }
  // Starts `fault` now, as a scenario's [[fault]] with at_s = now would
  // (its at_s is ignored; duration_s, axis, output and toggle_s are used),
  // so that a test can strike in whatever state the controller has reached.
  void inject(ScenarioFault fault);
  // Ends now every fault of `kind` in effect (a scenario's too).
  void clear(FaultKind kind);
  // The safe state: valve closed, pump off, both axes halted.
  bool in_safe_state() const;
  // The relays' lines now, as the panel reads them.
  RelayTruth relays() const;
  // The IR illuminator's line is at its active level: it lights the ground
  // within its range in the visible frames.
  bool illuminator_lit() const { return illuminator_.high == wiring_.illuminator_active_high; }
  // Both drives halted (commanded to stop, disabled, or stopped by a fault
  // of their own): the safe state's part that fail-operational water keeps.
  bool axes_halted() const;
  // Since when the world has been in the safe state, to the device step
  // (2 ms): the outputs take effect at the step after they are written.
  std::optional<double> safe_since_s() const { return safe_since_s_; }
  // A joint slower than this, deg/s, stands still. A halt commanded is not
  // a nozzle at rest: a drive brakes at its acceleration limit (half a
  // second from 30 deg/s at 60 deg/s^2) and its position loop settles after.
  static constexpr double kStillDps = 0.05;
  // Both joints' true speeds below kStillDps now, and since when they have
  // been, to the device step (with safe_since_s(): safe and still).
  bool axes_still() const { return axes_still_since_s_.has_value(); }
  std::optional<double> axes_still_since_s() const { return axes_still_since_s_; }
  // The true camera, through which the hil tests and the harness score
  // pixels: the world's own pose and OpenCV's lens, not the controller's
  // localiser.
  const TrueCamera& true_camera() const { return true_camera_; }
  // The joints' true angles (where the nozzle and camera point, behind the
  // gears' play and give), and their true speeds.
  geometry::JointAngles true_joints() const;
  struct JointSpeeds {
    double theta1_dps = 0.0;
    double theta2_dps = 0.0;
  };
  JointSpeeds true_joint_speeds() const {
    return {azimuth_.true_velocity_dps(), elevation_.true_velocity_dps()};
  }
  const Scenario& scenario() const { return scenario_; }
  // The water on the ground's surface at a point now, mm, and the steam
  // and smoke in the air (docs/simulator.md).
  double ground_water_mm(const Eigen::Vector2d& point_m) const;
  const std::vector<RenderedSteamPuff>& steam() const;
  // The last frame rendered, for recording.
  const cv::Mat& last_frame() const { return frame_; }

 private:
  class Camera;
  struct JetSample {
    double t_s;
    geometry::JointAngles joints;
    bool flowing;
  };
  void step_devices(double t_s, double dt_s);
  void step_water(double t_s, double dt_s);
  // The fires under the water of this step (physics/fire.hpp).
  void step_fires(double t_s, double dt_s);
  void apply_faults(double t_s);
  bool fault_active(FaultKind kind, double t_s, int axis = 0) const;
  // The fault of `kind` in effect at `t_s`, if any.
  const ScenarioFault* active_fault(FaultKind kind, double t_s, int axis = 0) const;
  bool alarm_line_active(double t_s) const;
  bool output_fault_active(std::string_view output, double t_s) const;
  const JetSample& jet_sample_at(double t_s) const;
  bool flowing_at(double t_s) const;
  void render_frame(std::uint64_t index);
  hal::Timestamp stamp(double t_s) const { return hal::Timestamp(hal::from_seconds(t_s)); }

  Scenario scenario_;
  SimWiring wiring_;
  geometry::RobotGeometry true_robot_;
  TrueCamera true_camera_;
  VirtualClock clock_;
  SimAxis azimuth_;
  SimAxis elevation_;
  SimFilter filter_;
  SimDigitalIn alarm_;
  SimDigitalIn estop_;
  SimDigitalIn flow_;
  SimDigitalOut valve_;
  SimDigitalOut pump_;
  SimDigitalOut fire_relay_;
  SimDigitalOut spraying_relay_;
  SimDigitalOut fault_relay_;
  SimDigitalOut illuminator_;
  std::unique_ptr<Camera> camera_;
  std::unique_ptr<hal::Devices> devices_;
  SceneRenderer renderer_;

  double now_s_ = 0.0;
  double next_water_s_ = 0.0;
  std::unique_ptr<physics::WaterPhysics> water_physics_;
  std::deque<JetSample> jet_history_;
  // Water in the air: where and when each step's water comes down, and its
  // footprint.
  struct WaterParcel {
    double lands_s;
    Eigen::Vector2d landing_m;
    double flight_s;
    Eigen::Vector2d along_unit;
    double along_spread_m;
    double across_spread_m;
    double flow_fraction;
    bool established;
  };
  std::vector<WaterParcel> parcels_;
  std::optional<WaterParcel> last_landed_;
  std::vector<physics::Fire> fire_physics_;
  std::unique_ptr<physics::WetGround> wet_ground_;
  std::unique_ptr<physics::SteamPlume> steam_;
  std::vector<FireTruth> fires_;  // their truth, as of the last water step
  WaterTruth water_;
  RenderedJet rendered_jet_;
  std::vector<RenderedFire> rendered_fires_;
  // The jet's centreline as last flown, and that flight's time and share
  // flown as a coherent core.
  std::vector<Eigen::Vector3d> trajectory_;
  double last_flight_s_ = 0.0;
  double last_core_fraction_ = 1.0;
  std::vector<FaultEvent> fault_events_;
  std::vector<bool> fault_started_;
  bool filter_was_requested_ = false;
  std::optional<double> safe_since_s_;
  std::optional<double> axes_still_since_s_;
  cv::Mat frame_;
};

}  // namespace firetrack::sim
