#pragma once
// What the supervisor's states share: the mission context. Each state
// (states.hpp) keeps its own data and reaches through this for the fires,
// the joint command, the filter, the water and the detectors; no state
// resets another's fields, and what outlives a state (the fires, the scan's
// progress, the water, the learned aim map) lives here.

#include <Eigen/Core>
#include <bitset>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "firetrack/control/aim_map.hpp"
#include "firetrack/control/aim_tracker.hpp"
#include "firetrack/control/control_config.hpp"
#include "firetrack/control/debounced_input.hpp"
#include "firetrack/control/jet_learning.hpp"
#include "firetrack/control/landing_by_change.hpp"
#include "firetrack/control/scan_planner.hpp"
#include "firetrack/control/spray_pattern.hpp"
#include "firetrack/control/supervisor_state.hpp"
#include "firetrack/control/test_shots.hpp"
#include "firetrack/geometry/aim_solver.hpp"
#include "firetrack/geometry/ballistics.hpp"
#include "firetrack/geometry/flame_base.hpp"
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
  std::optional<hal::Timestamp> water_at;  // flow confirmed on it (the latest time)
  bool out = false;                        // verified out
  // Beyond the fitted jet's reach ([control.reach]): since when.
  bool out_of_reach = false;
  std::optional<hal::Timestamp> out_of_reach_at;
  // Water has been on it since, and no settled landing has come within
  // reached_within_m of it yet: kept across the looks of an open-loop
  // check, cleared once the water reaches it.
  std::optional<hal::Timestamp> unreached_water_since;
  // The widest flame base seen of it (locate, the IR checks), m: what the
  // spray pattern covers ([control.sweep]).
  double base_width_m = 0.0;
};

// What the controller has learned of its jet, for the status and the records.
struct LearnedJetStatus {
  bool fitted = false;
  double drag_per_m = 0.0;  // the jet in use (the configured one before a fit)
  double nozzle_velocity_coefficient = 0.0;
  double reach_m = 0.0;  // within joint 2's limits
  std::size_t shots = 0;
  double rms_residual_m = 0.0;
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
  // Where the water is aimed off target_m by the spray pattern now (zero
  // without one): a sweep over a large fire puts it on the rim on purpose.
  Eigen::Vector2d spray_offset_m = Eigen::Vector2d::Zero();
  std::optional<Eigen::Vector2d> landing_m;
  std::optional<double> landing_error_m;
  // Fire or landing point cannot both be in view at this aim: open loop.
  bool open_loop = false;
  int corrections = 0;
  // Warnings ([control.reach]): the water on the target fire has not come
  // within reached_within_m of it for not_reached_warning_s (the water
  // stays on); a fire of this incident still burns beyond the jet's reach.
  bool water_not_reaching = false;
  bool fire_out_of_reach = false;
  LearnedJetStatus jet;
  // How the last visible frame's landing was found, the reference's state
  // and the window's spread (issue 18.1).
  LandingEvidence landing_evidence;
  std::optional<TransitionReason> fault;
  // Every fault present at the last cycle, by reason: the first named the
  // transition to fault, the others act too, and a reset waits for all.
  std::bitset<kTransitionReasonCount> faults_present;
  // In fault with the water kept on (a fault configured fail-operational).
  bool water_kept_in_fault = false;
  // Transitions a state asked for that the table does not have: a mistake
  // in the code, refused (the state stays) and counted, never silent.
  std::uint64_t illegal_transitions = 0;
  std::string last_illegal_transition;  // "scan -> soak (flame_absent)"
  std::uint64_t cycles = 0;
  hal::Timestamp cycle_at;  // when the last cycle began, on the devices' clock
  std::uint64_t frames = 0;
  // Delivered but not used: a header that does not fit, or torn (FrameCheck).
  std::uint64_t unusable_frames = 0;
  double last_cycle_ms = 0.0;  // the last cycle's work, wall clock, without the camera wait
  // The same work in the control thread's CPU time: what other processes on
  // the machine cannot lengthen (and, on the simulator, without the world's
  // rendering of the frame, which happens in the camera wait).
  double last_cycle_cpu_ms = 0.0;
  // How the landing is found now (docs/vision.md, "Night"), the IR
  // illuminator's output as commanded, and the last visible frame's mean
  // grey the light was judged by.
  ViewMode view_mode = ViewMode::daylight;
  bool illuminator_on = false;
  std::optional<double> visible_mean_grey;
  // Why the illuminator's output could not be written (empty: it could):
  // from then on the controller works as if it had none.
  std::string illuminator_failed;
};

// A fault present this cycle, the most severe first in a list.
struct ActiveFault {
  TransitionReason reason;
  std::string detail;
};

// What an operator asked for since the last cycle (the BMS, the daemon).
struct OperatorRequests {
  bool reset = false;
  bool maintenance = false;  // held, not a pulse: maintenance lasts while set
  bool test_shots = false;
  bool aim_map_reset = false;
};

// One cycle as the states see it.
struct Cycle {
  hal::Timestamp now;
  const hal::Frame* frame = nullptr;  // usable frames only (FrameCheck)
  std::span<const ActiveFault> faults;
};

// The joint angles of the last few cycles, so that a frame is localised
// with the joints at its capture rather than at its delivery.
class JointHistory {
 public:
  // min_spacing: a sample this soon after the last one kept is not kept,
  // so that a long stretch fits a short ring.
  explicit JointHistory(std::size_t capacity, hal::Duration min_spacing = {})
      : samples_(capacity), min_spacing_(min_spacing) {}
  void record(hal::Timestamp at, const geometry::JointAngles& joints);
  // The latest sample at or before `captured`; `fallback` where none is.
  geometry::JointAngles at(hal::Timestamp captured, const geometry::JointAngles& fallback) const;

 private:
  struct Sample {
    hal::Timestamp at;
    geometry::JointAngles joints;
  };
  std::vector<Sample> samples_;  // ring
  std::size_t next_ = 0;
  hal::Duration min_spacing_{};
  std::optional<hal::Timestamp> last_kept_;
};

// Places not to stop for: rejected candidates (for a while), fires that
// cannot be sprayed (for the incident).
class IgnoredPlaces {
 public:
  void add(const Eigen::Vector2d& ground_m, hal::Timestamp until) {
    places_.push_back({ground_m, until});
  }
  bool contains(const Eigen::Vector2d& ground_m, hal::Timestamp now, double radius_m) const;
  void clear() { places_.clear(); }

 private:
  struct Place {
    Eigen::Vector2d ground_m;
    hal::Timestamp until;
  };
  std::vector<Place> places_;
};

// The aim at a ground point for water: eq 8 and 9, the learned jet's
// elevation correction and the aim map's.
struct WaterAim {
  geometry::AimSolution solution;  // failure where the aim solver refuses the point
  // The jet in use does not land that far within joint 2's limits: the
  // command is then its farthest, on the point's bearing.
  bool beyond_reach = false;
};

// What the controller's jet model predicts at the current command.
struct JetPrediction {
  std::optional<Eigen::Vector2d> nozzle_px;  // where the jet enters the image
  std::optional<Eigen::Vector2d> landing_m;  // by the jet model, on the ground
  double flight_time_s = 1.0;
  double range_slope_m_per_deg = 1.0;
};

// The scan's progress, kept while a candidate is looked at.
struct ScanProgress {
  // The ring's turn in the plan's sweep order (ScanPlan::ring_in_turn).
  std::size_t turn = 0;
  bool sweep_forward = true;
  // The ring was started from where joint 1 happened to be (turns =
  // after_dwell): it is swept back to its other end before the next ring,
  // so each ring is covered whole in its turn.
  bool ring_started_part_way = false;
  // Rings swept since the last fire was verified out: as many as there are
  // rings cover the whole area, one more where the first starts part way.
  std::optional<std::size_t> rings_since_fire_out;
};

class MissionContext {
 public:
  MissionContext(const ControlConfig& config, const ControlModel& model, hal::Devices& devices,
                 const ScanPlan& plan);

  const ControlConfig& config;
  const ControlModel& model;
  hal::Devices& devices;
  const ScanPlan& plan;

  ControllerStatus status;
  OperatorRequests requests;

  struct Inputs {
    DebouncedInput alarm;
    DebouncedInput estop;
    DebouncedInput flow;
  } inputs;
  // The devices as read at the start of the cycle.
  struct Readings {
    hal::AxisStatus azimuth;
    hal::AxisStatus elevation;
    hal::FilterStatus filter;
  } read;
  JointHistory joint_history;
  // Longer and sparser: the joints each landing's water left the nozzle at
  // (a flight time before its frame), for the launch_aim loop.
  JointHistory launch_history;

  struct Vision {
    vision::FlameDetector flame_detector;
    vision::FlameTracker flame_tracker;
    vision::LandingPointDetector landing_detector;
    vision::FlameDetection flames;  // the last IR frame's
    vision::JetDetection jet;       // the last visible frame's
  } vision;
  // The water-off reference and the landing found by change against it.
  LandingByChange landing_by_change;

  // The incident: what was found, and where the water goes.
  std::vector<KnownFire> fires;
  IgnoredPlaces ignored;
  std::size_t target_fire = 0;
  ScanProgress scan;
  // After going idle with fires out (after_fires_out = idle), a new
  // incident needs the alarm to clear and be raised again.
  bool await_alarm_release = false;

  geometry::JointAngles command;  // being followed
  JetPrediction jet;
  // The last settled landing point of the closed loop (spray-track, soak).
  std::optional<Eigen::Vector2d> last_settled_landing_m;
  // The jet the last prediction was made with, and the learning's revision
  // then (aim_at moves the drift's offsets where a refit changed it).
  std::optional<geometry::JetParameters> predicted_with_;
  std::uint64_t predicted_with_revision_ = 0;
  AimTracker aim_tracker;
  // The points an area fire's water steps over (spray-track, soak).
  SprayPattern spray_pattern;
  AimMap aim_map;
  JetLearning jet_learning;
  bool aim_learned = false;  // the current aim has taught the map already
  // launch_aim: when the loop last taught the map and the jet (its aim
  // changes every correction, so it teaches once per settling time).
  std::optional<hal::Timestamp> learned_at;
  LightMode light;

  struct Water {
    std::optional<hal::Timestamp> valve_opened_at;
    bool confirmed = false;  // the flow switch confirmed it since the valve opened
    // The flow read when the valve opened, and whether it has dropped since.
    bool flow_at_opening = false;
    bool flow_dropped_since_opening = false;
  } water;

  // The filter move asked for, until it is done.
  struct FilterMove {
    std::optional<hal::Timestamp> requested_at;
    hal::FilterPosition from = hal::FilterPosition::unknown;
  } filter_move;

  TestShotRun test_run;  // the last test-shot sequence, kept after it ends
  hal::Timestamp started_at;
  std::optional<hal::Timestamp> last_frame_at;
  std::string failed_outputs;  // by the last write_outputs, for the fault record

  // Devices.
  // `retry`: ask again although this position is already requested (after
  // a filter fault, trying is the only way to know whether it is cleared).
  void request_filter(hal::FilterPosition position, hal::Timestamp now, bool retry = false);
  // A frame can be trusted once the filter has settled where it is wanted.
  bool trusted(const hal::Frame& frame, hal::FilterPosition wanted) const;
  geometry::JointAngles joints_at(hal::Timestamp captured) const;
  void move_axes(const geometry::JointAngles& target, double speed_dps);
  bool axes_on(const geometry::JointAngles& target, double tolerance_deg) const;
  bool axes_settled() const { return read.azimuth.settled && read.elevation.settled; }
  void halt_axes();
  // Each cycle, with its usable frame (or null): the frame is kept for the
  // water-off reference where it is a trusted visible one with the water
  // off and landed.
  void keep_water_off_frame(const hal::Frame* frame, hal::Timestamp now);
  // The valve may open: the water-off reference has its frames of the
  // still view, or waited long enough ([vision.reference]).
  bool ready_to_open(hal::Timestamp now) { return landing_by_change.ready_to_open(now); }
  // Valve open (and the pump, as configured), the flow to be confirmed.
  void open_water(hal::Timestamp now);
  // Valve closed, pump off, the flow no longer expected.
  void stop_water();
  // The flow switch confirms this opening's water: it reads flow, and the
  // reading is this opening's ([control.compensate] stale_flow_s).
  bool flow_confirms_opening(hal::Timestamp now);
  // Water off, no target, axes halted, outputs written now.
  void enter_safe_state();
  // No fire is being dealt with: the target, the landing point and its
  // error are absent (the BMS and the live view show them so).
  void forget_target();
  void write_outputs();

  // Geometry.
  // The joint command that puts a ground point at the camera's centre.
  geometry::JointAngles view_command(const Eigen::Vector2d& ground_m) const;
  // The IR frame's flames into vision.flames, each base measured at its
  // blob's end toward the ground below the camera at capture.
  void detect_flames(const cv::Mat& image, const geometry::JointAngles& at_capture);
  // The centre of what burns under a flame candidate, not its near rim.
  std::optional<Eigen::Vector2d> fire_ground(const vision::FlameCandidate& flame,
                                             const geometry::JointAngles& at_capture) const;
  // The same with the base's width across the view.
  std::optional<geometry::FlameBaseEstimate> fire_base(
      const vision::FlameCandidate& flame, const geometry::JointAngles& at_capture) const;
  // The target fire was seen with a base this wide: kept where the widest
  // (within [control.sweep] max_fire_diameter_m), the pattern widened and
  // the aim moved to the widened path's point.
  void saw_fire_width(KnownFire& fire, double base_width_m, hal::Timestamp now);
  bool ignored_at(const Eigen::Vector2d& ground_m, hal::Timestamp now) const;
  // The point, or where its bearing crosses the monitoring radius if it
  // lies beyond: no water goes farther (a fire on the radius is wetted up
  // to it).
  Eigen::Vector2d within_radius(const Eigen::Vector2d& ground_m) const;

  // The water's aim.
  // How long after an aim is reached its water can be measured: the
  // flight, then the settling margin.
  double settle_after_flight_s() const;
  // The aim for water at `target_m` (docs/aim-map.md): the aim solver's,
  // joint 2 corrected for the learned jet, and the aim map's correction
  // where `with_map`.
  WaterAim aim_for(const Eigen::Vector2d& target_m, double current_theta1_deg,
                   bool with_map = true) const;
  // Where the water goes for the target fire: the fire (its spray
  // pattern's current point on it), or for a fire beyond reach with
  // beyond_reach = "nearest" the nearest point reached.
  Eigen::Vector2d water_target_m() const;
  // The spray pattern over the target fire: started once a settled landing
  // has the water on it, stepped to its next point when due. True where the
  // aim moved.
  bool step_spray_pattern(hal::Timestamp now, const std::optional<Eigen::Vector2d>& settled);
  // Moves the aim as a step of the loop would move the water from `from_m`
  // to `to_m`, all of it (the tracker's command with it). True where it
  // moved.
  bool move_aim_between(const Eigen::Vector2d& from_m, const Eigen::Vector2d& to_m,
                        hal::Timestamp now);
  // The jet has been fitted to enough pairs ([control.reach] min_shots)
  // and `ground_m` lies farther than its reach by more than the margin.
  bool beyond_reach(const Eigen::Vector2d& ground_m) const;
  // Marks the target fire out of reach where it now is (once): true then.
  bool mark_out_of_reach(hal::Timestamp now);
  // Aims the water at water_target_m() by aim_for, the azimuth the loop
  // found kept, the loop's total bound counted from there.
  void aim_water_target(hal::Timestamp now);
  // The jet model's prediction at `command`; `aiming_at_fire` decides
  // whether the fire must be in view for the closed loop (test shots have
  // none).
  void predict_jet(const geometry::JointAngles& command, bool aiming_at_fire);
  // A new aim while spraying: move there, predict, and wait for it to settle.
  void aim_at(const geometry::JointAngles& command, double speed_dps, hal::Timestamp now);
  // One visible frame's landing point, gated and handed to the tracker.
  void observe_landing(const hal::Frame& frame);
  // The visible-frame part of the closed loop on the target fire; false
  // while the axes move.
  bool track_landing(hal::Timestamp now, const hal::Frame* frame);
  // Low light without an illuminator, or lit but blind: the water aimed at
  // the target from the flame's localisation alone, re-aimed as that moves;
  // no landing.
  bool track_flame_only(hal::Timestamp now);
  // The last visible frame judged showed a landing (landed).
  bool landing_seen() const;
  // Lit but blind (flame-only with the illuminator on): a steady, trusted
  // lit frame is still judged, and tells the light mode what it showed.
  void look_while_blind(hal::Timestamp now, const hal::Frame* frame);
  // Once a cycle after the state stepped: the light judged from a trusted
  // visible frame, the mode and the illuminator set for the state.
  void step_light(hal::Timestamp now, const hal::Frame* frame);
  // After the jet in use changed: where the learned jet says the water
  // target needs more than one correction step of joint 2 from the command
  // that put the water at `settled_landing_m` (or whatever it needs, with
  // `even_within_a_step`), aim there (this window's azimuth error corrected
  // as a step of the loop), the loop's total bound counted from there. True
  // where it did.
  bool reaim_with_learned_jet(hal::Timestamp now, const Eigen::Vector2d& settled_landing_m,
                              bool even_within_a_step = false);
  // A settled landing at the current command: the jet learns the pair (and
  // the aim map is re-based on a new jet), then the map learns what the aim
  // for that landing point lacked. True where the jet in use changed.
  bool learn_from_landing(const Eigen::Vector2d& settled_landing_m);
  // The map learns what the aim for that landing point lacked at the
  // current command.
  void teach_aim_map(const Eigen::Vector2d& settled_landing_m);
  // The warnings and the learned jet's summary in the status, once a
  // cycle; `in_incident`: an incident state.
  void update_status(hal::Timestamp now, bool in_incident);
};

}  // namespace firetrack::control
