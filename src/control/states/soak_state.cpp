// Soak: the flame is gone; keep the water where the fire was for a while.

#include "firetrack/control/states.hpp"

namespace firetrack::control {

void SoakState::enter(MissionContext& mission, hal::Timestamp now) {
  entered_at_ = now;
  mission.request_filter(hal::FilterPosition::visible, now);
}

std::optional<Next> SoakState::step(MissionContext& mission, const Cycle& cycle) {
  if (cycle.now - entered_at_ < hal::from_seconds(mission.config.soak.soak_s)) {
    // Soaking puts the water where the fire was: keep the landing on it.
    mission.track_landing(cycle.now, cycle.frame);
    return std::nullopt;
  }
  return Next{VerifyState(), TransitionReason::soak_complete, {}};
}

}  // namespace firetrack::control
