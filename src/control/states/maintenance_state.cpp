// Maintenance: inhibited by an operator, no automatic action; the BMS or
// the daemon may fire the commissioning test shots (TestShotSequence) or
// reset the aim map here.

#include "firetrack/control/states.hpp"

namespace firetrack::control {

void MaintenanceState::enter(MissionContext& mission, hal::Timestamp) {
  mission.enter_safe_state();
}

void MaintenanceState::exit(MissionContext& mission, TransitionReason reason,
                            const std::string& detail) {
  if (mission.test_run.phase != TestShotPhase::running || !shots_) return;
  shots_->exit(mission, TestShotPhase::aborted,
               std::string(name(reason)) + (detail.empty() ? "" : ": " + detail));
}

std::optional<Next> MaintenanceState::step(MissionContext& mission, const Cycle& cycle) {
  if (!mission.requests.maintenance) {
    // exit() ends a running sequence on the way out.
    return Next{IdleState(), TransitionReason::maintenance_ended, {}};
  }
  if (mission.requests.aim_map_reset) {
    // What the site taught, both halves: the map is relative to the jet.
    mission.aim_map.reset();
    mission.jet_learning.reset();
  }
  if (mission.requests.test_shots && mission.test_run.phase != TestShotPhase::running) {
    shots_.emplace();
    shots_->enter(mission, cycle.now);
  }
  if (mission.test_run.phase != TestShotPhase::running || !shots_) return std::nullopt;
  // The raw input, not the debounced one: stopping the test water can only
  // make things safer, so it does not wait out the debounce.
  if (mission.inputs.alarm.raw_active() || mission.status.alarm) {
    shots_->exit(mission, TestShotPhase::aborted, "the fire alarm was raised");
    mission.test_run.aborted_by_alarm = true;
    return std::nullopt;
  }
  return shots_->step(mission, cycle);
}

}  // namespace firetrack::control
