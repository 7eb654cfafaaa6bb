#pragma once
// The supervisor: one control cycle at a time, paced by the camera, it
// reads the devices, decides, and writes commands. It sees only hal/
// interfaces, so the same code runs a robot or the simulator. It never
// throws from a cycle and never blocks beyond the camera's wait.

#include <Eigen/Core>
#include <bitset>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "firetrack/control/aim_map.hpp"
#include "firetrack/control/aim_tracker.hpp"
#include "firetrack/control/control_config.hpp"
#include "firetrack/control/debounced_input.hpp"
#include "firetrack/control/frame_check.hpp"
#include "firetrack/control/scan_planner.hpp"
#include "firetrack/control/supervisor_state.hpp"
#include "firetrack/control/test_shots.hpp"
#include "firetrack/control/transition_log.hpp"
#include "firetrack/geometry/aim_solver.hpp"
#include "firetrack/geometry/ballistics.hpp"
#include "firetrack/geometry/localisation.hpp"
#include "firetrack/hal/devices.hpp"
#include "firetrack/vision/flame_detector.hpp"
#include "firetrack/vision/flame_tracker.hpp"
#include "firetrack/vision/landing_detector.hpp"

namespace firetrack::control {

// What the controller believes about its robot: the configuration's model.
struct ControlModel {
  const geometry::GroundLocaliser& localiser;
  const geometry::AimSolver& aim_solver;
  const geometry::JetBallistics& jet;
};

// A fire the controller has confirmed (inside the radius or not).
struct KnownFire {
  Eigen::Vector2d ground_m = Eigen::Vector2d::Zero();
  hal::Timestamp confirmed_at;
  bool inside_radius = true;
  bool reachable = true;
  std::optional<hal::Timestamp> water_at;  // flow confirmed on it
  bool out = false;                        // verified out
};

struct ControllerStatus {
  SupervisorState state = SupervisorState::idle;
  bool alarm = false;
  bool estop = false;
  bool water_flow = false;
  bool valve_open = false;
  bool pump_on = false;
  geometry::JointAngles joints;  // actual, joint angles
  std::optional<Eigen::Vector2d> target_m;
  std::optional<Eigen::Vector2d> landing_m;
  std::optional<double> landing_error_m;
  // Fire or landing point cannot both be in view at this aim: open loop.
  bool open_loop = false;
  int corrections = 0;
  std::optional<TransitionReason> fault;
  // Every fault present at the last cycle, by reason: the first named the
  // transition to fault, the others act too, and a reset waits for all.
  std::bitset<kTransitionReasonCount> faults_present;
  // In fault with the water kept on (a fault configured fail-operational).
  bool water_kept_in_fault = false;
  std::uint64_t cycles = 0;
  hal::Timestamp cycle_at;  // when the last cycle began, on the devices' clock
  std::uint64_t frames = 0;
  // Delivered but not used: a header that does not fit, or torn (FrameCheck).
  std::uint64_t unusable_frames = 0;
  double last_cycle_ms = 0.0;  // the last cycle's work, wall clock, without the camera wait
};

class Controller {
 public:
  // Throws std::invalid_argument where the configuration cannot work (an
  // impossible scan, bad parameters): found at start, never mid-incident.
  Controller(const ControlConfig& config, const ControlModel& model, hal::Devices& devices);

  // One cycle: wait for a frame (at most one frame period), then decide.
  void step();

  // Operator requests, taken at the next cycle.
  void request_reset() { reset_requested_ = true; }
  void request_maintenance(bool on) { maintenance_requested_ = on; }
  // In maintenance only, with [control.test_shots] enabled and the fire
  // alarm quiet: fire the configured test shots (test_shots() says what
  // became of the request). Any transition out of maintenance, or the fire
  // alarm, aborts the sequence at once.
  void request_test_shots() { test_shots_requested_ = true; }
  // In maintenance only (elsewhere ignored): forget the learned aim map.
  void request_aim_map_reset() { aim_map_reset_requested_ = true; }
  // The daemon is stopping: valve closed, pump off, axes halted, now; the
  // cycles after this keep them so.
  void shut_down();

  SupervisorState state() const { return status_.state; }
  const ControllerStatus& status() const { return status_; }
  const TransitionLog& transitions() const { return transitions_; }
  const std::vector<KnownFire>& fires() const { return fires_; }
  const ScanPlan& scan_plan() const { return plan_; }
  // The last detections, for recording and a live view: the jet on the last
  // visible frame used, the flames on the last IR frame used.
  const vision::JetDetection& last_jet() const { return jet_detection_; }
  const vision::FlameDetection& last_flames() const { return flame_detection_; }
  // This cycle's frame, for recording: valid until the next step(); null
  // where the camera delivered none, or one whose header does not fit.
  const hal::Frame* last_frame() const { return frame_delivered_ ? &frame_ : nullptr; }
  // The joint command being followed (the aim while spraying).
  const geometry::JointAngles& command() const { return command_; }
  // Where the controller expects the jet to enter the image at its aim.
  const std::optional<Eigen::Vector2d>& predicted_nozzle_px() const { return nozzle_px_; }
  // The site's first-shot corrections, learned from every settled shot:
  // the app loads it before the first incident and saves it after each
  // (app::AimMapStore). Replace or reset it only between cycles.
  AimMap& aim_map() { return aim_map_; }
  const AimMap& aim_map() const { return aim_map_; }
  // The last test-shot sequence (docs/commissioning-shots.md).
  const TestShotRun& test_shots() const { return test_run_; }

 private:
  enum class ScanPhase { positioning, sweeping };
  enum class SprayPhase { watching, ir_check };

  // Cycle parts (controller.cpp).
  void read_inputs(hal::Timestamp now);
  struct ActiveFault {
    TransitionReason reason;
    std::string detail;
  };
  // Every fault present now, the most severe first.
  std::vector<ActiveFault> active_faults(hal::Timestamp now, hal::CameraResult camera);
  void write_outputs();
  bool transition(SupervisorState to, TransitionReason reason, std::string detail = {});
  void enter_safe_state();
  // The configured safe state for the fault that caused the transition.
  void enter_fault_state(TransitionReason fault, hal::Timestamp now);
  void run_fault(hal::Timestamp now, const std::vector<ActiveFault>& faults);
  // The alarm has cleared and, as configured, that ends the incident now:
  // true after the transition to idle.
  bool alarm_cleared_ends_incident();
  bool trusted(const hal::Frame& frame, hal::FilterPosition wanted) const;
  // `retry`: ask again although this position is already requested (after
  // a filter fault, trying is the only way to know whether it is cleared).
  void request_filter(hal::FilterPosition position, hal::Timestamp now, bool retry = false);
  geometry::JointAngles joints_at(hal::Timestamp captured) const;
  void move_axes(const geometry::JointAngles& target, double speed_dps);
  bool axes_on(const geometry::JointAngles& target, double tolerance_deg) const;
  void halt_axes();

  // States (controller_search.cpp: idle, scan, locate).
  void run_idle(hal::Timestamp now);
  void enter_scan(bool resume);
  void run_scan(hal::Timestamp now, const hal::Frame* frame);
  void enter_locate(const Eigen::Vector2d& candidate_m);
  void run_locate(hal::Timestamp now, const hal::Frame* frame);
  bool ignored(const Eigen::Vector2d& ground_m) const;
  // The joint command that puts a ground point at the camera's centre.
  geometry::JointAngles view_command(const Eigen::Vector2d& ground_m) const;
  void enter_verify(hal::Timestamp now);
  // Valve closed, pump off, the flow no longer expected.
  void stop_water();
  // The centre of what burns under a flame candidate, not its near rim.
  std::optional<Eigen::Vector2d> fire_ground(const vision::FlameCandidate& flame,
                                             const geometry::JointAngles& at_capture) const;

  // States (controller_spray.cpp: compensate, spray_track, soak, verify).
  void enter_compensate(std::size_t fire, hal::Timestamp now);
  void run_compensate(hal::Timestamp now);
  void enter_spray(hal::Timestamp now);
  void run_spray(hal::Timestamp now, const hal::Frame* frame);
  void run_soak(hal::Timestamp now, const hal::Frame* frame);
  void run_verify(hal::Timestamp now, const hal::Frame* frame);
  void aim_at(const geometry::JointAngles& command, double speed_dps, hal::Timestamp now);
  void predict_jet(const geometry::JointAngles& command);
  void observe_landing(const hal::Frame& frame);
  // The visible-frame part of the closed loop; false while the axes move.
  bool track_landing(hal::Timestamp now, const hal::Frame* frame);
  void ir_check(hal::Timestamp now, const hal::Frame* frame);
  // Each settled aim's landing point teaches the map once.
  void learn_aim(const Eigen::Vector2d& settled_landing_m);
  // The map learns what the model's aim for that landing point lacked at
  // the current command.
  void teach_aim_map(const Eigen::Vector2d& settled_landing_m);

  // Maintenance and its test shots (controller_test_shots.cpp).
  void run_maintenance(hal::Timestamp now, const hal::Frame* frame);
  void start_test_shots(hal::Timestamp now);
  void aim_test_shot(hal::Timestamp now);
  void run_test_shot(hal::Timestamp now, const hal::Frame* frame);
  // Water off, axes halted, the run marked ended.
  void end_test_shots(TestShotPhase phase, std::string reason);

  ControlConfig config_;
  ControlModel model_;
  hal::Frame frame_;
  bool frame_delivered_ = false;
  FrameCheck frame_check_;
  // Why the frames since the last usable one could not be used, for the
  // camera stall's record; empty where none arrived at all.
  std::string unusable_since_usable_;
  hal::Devices& devices_;
  ScanPlan plan_;

  vision::FlameDetector flame_detector_;
  vision::FlameTracker flame_tracker_;
  vision::LandingPointDetector landing_detector_;
  vision::FlameDetection flame_detection_;
  vision::JetDetection jet_detection_;

  DebouncedInput alarm_;
  DebouncedInput estop_;
  DebouncedInput flow_;
  ControllerStatus status_;
  TransitionLog transitions_;
  std::vector<KnownFire> fires_;
  struct IgnoredPlace {
    Eigen::Vector2d ground_m;
    hal::Timestamp until;
  };
  std::vector<IgnoredPlace> ignored_m_;  // rejected candidates and fires not to spray
  bool reset_requested_ = false;
  bool shut_down_ = false;
  // After going idle with fires out (after_fires_out = idle), a new
  // incident needs the alarm to clear and be raised again.
  bool await_alarm_release_ = false;
  // Fault: until when kept water may flow; axes to power off once halted.
  std::optional<hal::Timestamp> kept_water_until_;
  // A reset sent the drives a fault reset: until when it waits for them to
  // report healthy before the reset lapses.
  std::optional<hal::Timestamp> axis_reset_until_;
  bool disable_axes_when_halted_ = false;
  bool maintenance_requested_ = false;
  bool test_shots_requested_ = false;
  bool aim_map_reset_requested_ = false;
  // Test shots.
  enum class TestShotStep { aiming, watering, pausing };
  TestShotRun test_run_;
  std::vector<geometry::JointAngles> test_plan_;
  std::size_t test_index_ = 0;
  TestShotStep test_step_ = TestShotStep::aiming;
  hal::Timestamp test_step_since_;
  std::optional<Eigen::Vector2d> test_shot_landing_m_;  // the shot's last settled landing
  std::string failed_outputs_;  // by the last write_outputs, for the fault record

  // Devices as last read.
  hal::AxisStatus azimuth_;
  hal::AxisStatus elevation_;
  hal::FilterStatus filter_;
  struct JointSample {
    hal::Timestamp at;
    geometry::JointAngles joints;
  };
  std::vector<JointSample> joint_history_;  // ring
  std::size_t joint_history_next_ = 0;

  // Timing.
  hal::Timestamp started_at_;
  hal::Timestamp state_since_;
  std::optional<hal::Timestamp> last_frame_at_;
  std::optional<hal::Timestamp> filter_requested_at_;
  hal::FilterPosition filter_from_ = hal::FilterPosition::unknown;
  std::optional<hal::Timestamp> valve_opened_at_;
  bool water_confirmed_ = false;

  // Scan.
  std::size_t ring_ = 0;
  bool sweep_forward_ = true;
  ScanPhase scan_phase_ = ScanPhase::positioning;
  // Rings swept since the last fire was verified out: one more than there
  // are rings covers the whole area (the first one starts part way).
  std::optional<std::size_t> rings_since_fire_out_;
  // Locate.
  Eigen::Vector2d candidate_m_ = Eigen::Vector2d::Zero();
  bool locate_aimed_ = false;
  int locate_frames_ = 0;
  // Spray.
  std::size_t target_fire_ = 0;
  geometry::JointAngles command_;
  AimTracker aim_tracker_;
  AimMap aim_map_;
  // The current aim has taught the map already: one sample per settled aim.
  bool aim_learned_ = false;
  std::optional<Eigen::Vector2d> nozzle_px_;            // where the jet enters the image
  std::optional<Eigen::Vector2d> predicted_landing_m_;  // by the jet model, at command_
  double flight_time_s_ = 1.0;
  double range_slope_m_per_deg_ = 1.0;
  SprayPhase spray_phase_ = SprayPhase::watching;
  hal::Timestamp next_ir_check_at_;
  int ir_frames_ = 0;
  int ir_hits_ = 0;
  std::vector<Eigen::Vector2d> ir_fire_m_;
  int absent_checks_ = 0;
  hal::Timestamp spray_started_at_;
  // Verify looks from where the camera sees the fire; it starts counting
  // once the axes are there.
  std::optional<hal::Timestamp> verify_looking_since_;
};

}  // namespace firetrack::control
