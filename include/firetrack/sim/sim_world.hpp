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

#include "firetrack/geometry/ballistics.hpp"
#include "firetrack/hal/devices.hpp"
#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/scene_renderer.hpp"
#include "firetrack/sim/sim_devices.hpp"
#include "firetrack/sim/true_camera.hpp"
#include "firetrack/sim/virtual_clock.hpp"

namespace firetrack::sim {

namespace physics {
class Fire;
}

// How the devices are wired, as the controller's configuration says: the
// world must read the same lines the same way.
struct SimWiring {
  bool alarm_active_high = true;
  bool estop_active_high = false;  // a healthy e-stop circuit reads high
  bool flow_active_high = true;
  bool valve_active_high = true;
  bool pump_active_high = true;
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
};

struct WaterTruth {
  bool valve_open = false;
  bool pump_on = false;
  bool flowing = false;  // water leaves the nozzle
  bool landing = false;  // water reaches the ground now
  Eigen::Vector2d landing_m = Eigen::Vector2d::Zero();
  double splash_radius_m = 0.0;
  double flight_time_s = 0.0;
  double pressure_mpa = 0.0;
};

struct FaultEvent {
  FaultKind kind;
  double at_s = 0.0;  // when it took effect (a jammed filter: at the first move it stopped)
  std::optional<double> end_s;
};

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
  // Both drives halted (commanded to stop, disabled, or stopped by a fault
  // of their own): the safe state's part that fail-operational water keeps.
  bool axes_halted() const;
  // Since when the world has been in the safe state, to the device step
  // (2 ms): the outputs take effect at the step after they are written.
  std::optional<double> safe_since_s() const { return safe_since_s_; }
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
  double pressure_at(double t_s) const;
  void render_frame(std::uint64_t index);
  hal::Timestamp stamp(double t_s) const { return hal::Timestamp(hal::from_seconds(t_s)); }

  Scenario scenario_;
  SimWiring wiring_;
  geometry::RobotGeometry true_robot_;
  TrueCamera true_camera_;
  geometry::JetParameters jet_parameters_;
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
  std::unique_ptr<Camera> camera_;
  std::unique_ptr<hal::Devices> devices_;
  SceneRenderer renderer_;

  double now_s_ = 0.0;
  double next_water_s_ = 0.0;
  std::optional<double> valve_opened_s_;
  std::deque<JetSample> jet_history_;
  // Water in the air: where and when each step's water comes down.
  struct WaterParcel {
    double lands_s;
    Eigen::Vector2d landing_m;
    double flight_s;
  };
  std::vector<WaterParcel> parcels_;
  std::optional<WaterParcel> last_landed_;
  std::vector<physics::Fire> fire_physics_;
  std::vector<FireTruth> fires_;  // their truth, as of the last water step
  WaterTruth water_;
  RenderedJet rendered_jet_;
  std::vector<RenderedFire> rendered_fires_;
  std::vector<Eigen::Vector3d> trajectory_;
  std::vector<FaultEvent> fault_events_;
  std::vector<bool> fault_started_;
  bool filter_was_requested_ = false;
  std::optional<double> safe_since_s_;
  cv::Mat frame_;
};

}  // namespace firetrack::sim
