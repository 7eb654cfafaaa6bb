#pragma once
// The supervisor's states, one type each (as ArduPilot's flight modes):
// enter() when the state is entered, step() once a cycle, exit() when it is
// left. A state's own data lives in it and starts afresh each time it is
// entered; what outlives it is in the MissionContext. A state never moves
// the supervisor itself: step() returns the transition it asks for, and the
// Controller checks it against the table (transition_table.hpp) before any
// exit() or enter() runs.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "firetrack/control/mission.hpp"

namespace firetrack::control {

struct Next;  // below, once every state type is known

class IdleState {
 public:
  static constexpr SupervisorState kId = SupervisorState::idle;
  // `until_alarm_released`: every fire is out; a new incident needs the
  // alarm to clear and be raised again.
  explicit IdleState(bool until_alarm_released = false)
      : until_alarm_released_(until_alarm_released) {}
  void enter(MissionContext& mission, hal::Timestamp now);
  std::optional<Next> step(MissionContext& mission, const Cycle& cycle);
  void exit(MissionContext&, TransitionReason, const std::string&) {}

 private:
  bool until_alarm_released_;
};

class ScanState {
 public:
  static constexpr SupervisorState kId = SupervisorState::scan;
  enum class Start {
    new_incident,    // the alarm was raised: no fires known yet
    resume,          // back from a candidate: the same ring, the same way
    after_fire_out,  // a fire was put out: a full scan for others
  };
  explicit ScanState(Start start) : start_(start) {}
  void enter(MissionContext& mission, hal::Timestamp now);
  std::optional<Next> step(MissionContext& mission, const Cycle& cycle);
  void exit(MissionContext&, TransitionReason, const std::string&) {}

 private:
  // Move to the ring's elevation at the current azimuth, then sweep.
  void position_on_ring(MissionContext& mission);
  enum class Phase { positioning, sweeping };
  Start start_;
  Phase phase_ = Phase::positioning;
};

class LocateState {
 public:
  static constexpr SupervisorState kId = SupervisorState::locate;
  explicit LocateState(const Eigen::Vector2d& candidate_m) : candidate_m_(candidate_m) {}
  void enter(MissionContext& mission, hal::Timestamp now);
  std::optional<Next> step(MissionContext& mission, const Cycle& cycle);
  void exit(MissionContext&, TransitionReason, const std::string&) {}
  const Eigen::Vector2d& candidate_m() const { return candidate_m_; }

 private:
  void turn_to_view(MissionContext& mission);

  Eigen::Vector2d candidate_m_;
  bool aimed_ = false;
  int frames_ = 0;
};

class CompensateState {
 public:
  static constexpr SupervisorState kId = SupervisorState::compensate;
  explicit CompensateState(std::size_t fire) : fire_(fire) {}
  void enter(MissionContext& mission, hal::Timestamp now);
  std::optional<Next> step(MissionContext& mission, const Cycle& cycle);
  void exit(MissionContext&, TransitionReason, const std::string&) {}

 private:
  std::size_t fire_;
};

class SprayTrackState {
 public:
  static constexpr SupervisorState kId = SupervisorState::spray_track;
  void enter(MissionContext& mission, hal::Timestamp now);
  std::optional<Next> step(MissionContext& mission, const Cycle& cycle);
  void exit(MissionContext&, TransitionReason, const std::string&) {}

 private:
  // A look through the IR filter: is the flame still there, and where.
  std::optional<Next> ir_check(MissionContext& mission, const Cycle& cycle);
  enum class Phase { watching, ir_check };
  Phase phase_ = Phase::watching;
  hal::Timestamp started_at_;
  hal::Timestamp next_ir_check_at_;
  int ir_frames_ = 0;
  int ir_hits_ = 0;
  std::vector<Eigen::Vector2d> ir_fire_m_;
  std::vector<double> ir_width_m_;  // the base widths seen with them, m
  int absent_checks_ = 0;
};

class SoakState {
 public:
  static constexpr SupervisorState kId = SupervisorState::soak;
  void enter(MissionContext& mission, hal::Timestamp now);
  std::optional<Next> step(MissionContext& mission, const Cycle& cycle);
  void exit(MissionContext&, TransitionReason, const std::string&) {}

 private:
  hal::Timestamp entered_at_;
};

class VerifyState {
 public:
  static constexpr SupervisorState kId = SupervisorState::verify;
  void enter(MissionContext& mission, hal::Timestamp now);
  std::optional<Next> step(MissionContext& mission, const Cycle& cycle);
  void exit(MissionContext&, TransitionReason, const std::string&) {}

 private:
  // Verify looks from where the camera sees the fire; it starts counting
  // once the axes are there.
  std::optional<hal::Timestamp> looking_since_;
  // The last frame with a flame near the fire, confirmed or not: a far
  // fire's flames knocked down by the water show in some frames only, and
  // are not a fire out.
  std::optional<hal::Timestamp> flame_seen_at_;
};

class FaultState {
 public:
  static constexpr SupervisorState kId = SupervisorState::fault;
  explicit FaultState(TransitionReason cause) : cause_(cause) {}
  // The configured safe state for the cause (or the water kept on, where
  // configured fail-operational).
  void enter(MissionContext& mission, hal::Timestamp now);
  std::optional<Next> step(MissionContext& mission, const Cycle& cycle);
  void exit(MissionContext& mission, TransitionReason, const std::string&);

 private:
  // Until when kept water may flow.
  std::optional<hal::Timestamp> kept_water_until_;
  // A reset sent the drives a fault reset: until when it waits for them to
  // report healthy before the reset lapses.
  std::optional<hal::Timestamp> axis_reset_until_;
  bool disable_axes_when_halted_ = false;
  TransitionReason cause_;
};

// Maintenance's test-shot sequence (docs/commissioning-shots.md): each
// configured aim in turn, the water on for the configured time, the pair
// (command, the landing point settled in view) recorded in the mission's
// TestShotRun and taught to the aim map, the water off for a pause.
class TestShotSequence {
 public:
  // Plans the shots and aims the first; refused (the run marked aborted)
  // where test shots are not enabled or the fire alarm is active.
  void enter(MissionContext& mission, hal::Timestamp now);
  std::optional<Next> step(MissionContext& mission, const Cycle& cycle);
  // Ends the run: water off, axes halted, `phase` and `reason` recorded.
  void exit(MissionContext& mission, TestShotPhase phase, std::string reason);

 private:
  void aim(MissionContext& mission, hal::Timestamp now);
  enum class Step { aiming, watering, pausing };
  std::vector<geometry::JointAngles> plan_;
  std::size_t index_ = 0;
  Step step_ = Step::aiming;
  hal::Timestamp step_since_;
  std::optional<Eigen::Vector2d> landing_m_;  // the shot's last settled landing
};

class MaintenanceState {
 public:
  static constexpr SupervisorState kId = SupervisorState::maintenance;
  void enter(MissionContext& mission, hal::Timestamp now);
  std::optional<Next> step(MissionContext& mission, const Cycle& cycle);
  // Leaving maintenance ends a test-shot sequence first, so that no state
  // after it (not even a fail-operational fault) finds the test water on.
  void exit(MissionContext& mission, TransitionReason reason, const std::string& detail);

 private:
  std::optional<TestShotSequence> shots_;
};

using State = std::variant<IdleState, ScanState, LocateState, CompensateState, SprayTrackState,
                           SoakState, VerifyState, FaultState, MaintenanceState>;

// A transition a state asks for: the state to enter, built with what it
// needs, and the named reason with its detail.
struct Next {
  State to;
  TransitionReason reason;
  std::string detail;
};

inline SupervisorState id_of(const State& state) {
  return std::visit([](const auto& alternative) { return alternative.kId; }, state);
}

}  // namespace firetrack::control
