// Idle: waiting for the fire alarm, the water off and the IR filter in.

#include "firetrack/control/states.hpp"

namespace firetrack::control {

void IdleState::enter(MissionContext& mission, hal::Timestamp) {
  mission.enter_safe_state();
  if (until_alarm_released_) mission.await_alarm_release = true;
}

std::optional<Next> IdleState::step(MissionContext& mission, const Cycle& cycle) {
  mission.request_filter(hal::FilterPosition::ir_in, cycle.now);
  if (!mission.status.alarm) mission.await_alarm_release = false;
  if (mission.status.alarm && !mission.await_alarm_release) {
    return Next{ScanState(ScanState::Start::new_incident), TransitionReason::alarm_raised, {}};
  }
  return std::nullopt;
}

}  // namespace firetrack::control
