// Compensate: aim at the fire by eq 8 and 9 (with the site's learned
// correction), open the water once there, and wait for the flow switch.

#include <sstream>

#include "firetrack/control/states.hpp"

namespace firetrack::control {

void CompensateState::enter(MissionContext& mission, hal::Timestamp now) {
  mission.target_fire = fire_;
  mission.scan.rings_since_fire_out.reset();
  mission.status.target_m = mission.fires[fire_].ground_m;
  // Eq 8 and 9, joint 2 corrected for the learned jet, and the site's
  // learned correction (bounded by the map itself): what the closed loop
  // had to add here before, added before the first shot. At the fire, or
  // at the nearest point reached for one beyond reach (as configured).
  const WaterAim aim = mission.aim_for(mission.water_target_m(), mission.status.joints.theta1_deg);
  mission.command = aim.solution.command;
  mission.aim_learned = false;
  mission.learned_at.reset();
  mission.last_settled_landing_m.reset();
  // An area fire's pattern starts afresh once the water is on it again.
  mission.spray_pattern.reset();
  mission.move_axes(mission.command, mission.config.compensate.move_speed_dps);
  mission.predict_jet(mission.command, true);
  mission.request_filter(hal::FilterPosition::visible, now);
  mission.status.valve_open = false;
  mission.water.valve_opened_at.reset();
  mission.water.confirmed = false;
}

std::optional<Next> CompensateState::step(MissionContext& mission, const Cycle& cycle) {
  const hal::Timestamp now = cycle.now;
  const CompensateConfig& compensate = mission.config.compensate;
  if (!mission.water.valve_opened_at) {
    if (mission.axes_on(mission.command, compensate.on_target_tolerance_deg) &&
        mission.ready_to_open(now)) {
      mission.open_water(now);
    }
    return std::nullopt;
  }
  if (mission.flow_confirms_opening(now)) {
    mission.water.confirmed = true;
    mission.fires[fire_].water_at = now;
    if (!mission.fires[fire_].unreached_water_since) {
      mission.fires[fire_].unreached_water_since = now;
    }
    std::ostringstream detail;
    detail << "aim theta1 " << mission.command.theta1_deg << " theta2 "
           << mission.command.theta2_deg << " deg"
           << (mission.status.open_loop
                   ? ", open loop: the fire or the landing point is out of view"
                   : "");
    return Next{SprayTrackState(), TransitionReason::water_confirmed, detail.str()};
  }
  if (now - *mission.water.valve_opened_at > hal::from_seconds(compensate.flow_confirm_timeout_s)) {
    return Next{FaultState(TransitionReason::no_water_flow), TransitionReason::no_water_flow,
                "the flow switch did not confirm water after the valve opened"};
  }
  return std::nullopt;
}

}  // namespace firetrack::control
