// The mission's part in seeing at low light: judging the light once a
// cycle, and flame-only tracking where it is too dark to find the landing
// and there is no illuminator (light_mode.hpp, docs/vision.md "Night").

#include "firetrack/control/mission.hpp"

namespace firetrack::control {

void MissionContext::step_light(hal::Timestamp now, const hal::Frame* frame) {
  if (frame != nullptr && wants_landing_view(status.state) &&
      trusted(*frame, hal::FilterPosition::visible)) {
    light.observe_visible(*frame);
  }
  const bool was_lit = light.illuminator_on();
  light.update(status.state, now);
  if (light.illuminator_on() != was_lit) {
    // The water-off frames (or the reference) were lit otherwise than the
    // frames to be judged: all of the view would be change.
    landing_by_change.reference().forget(
        light.illuminator_on() ? "the illuminator went on: water-off frames kept afresh"
                               : "the illuminator went off: water-off frames kept afresh");
  }
  status.view_mode = light.mode();
  status.illuminator_on = light.illuminator_on();
  status.visible_mean_grey = light.last_mean_grey();
}

bool MissionContext::landing_seen() const {
  return vision.jet.found && vision.jet.status == vision::LandingStatus::landed;
}

void MissionContext::look_while_blind(hal::Timestamp now, const hal::Frame* frame) {
  if (frame == nullptr || !trusted(*frame, hal::FilterPosition::visible) ||
      !axes_on(command, config.compensate.on_target_tolerance_deg)) {
    return;
  }
  observe_landing(*frame);
  light.landing_search(landing_seen(), now, config.light.blind_after_s + settle_after_flight_s());
}

bool MissionContext::track_flame_only(hal::Timestamp now) {
  request_filter(hal::FilterPosition::visible, now);
  // No landing is measured: none is reported, and none is learned from.
  status.landing_m.reset();
  status.landing_error_m.reset();
  const bool steady = axes_on(command, config.compensate.on_target_tolerance_deg);
  if (!steady || target_fire >= fires.size()) return steady;
  // The fire's centre follows its IR checks (spray-track); the water
  // follows the fire by the aim solver, the learned jet and the aim map.
  const Eigen::Vector2d target = water_target_m();
  if (!light.aimed_at_m) {
    light.aimed_at_m = target;  // compensate aimed there
    return steady;
  }
  if ((target - *light.aimed_at_m).norm() < config.light.flame_only_reaim_m) return steady;
  const WaterAim aim = aim_for(target, command.theta1_deg);
  light.aimed_at_m = target;
  if (aim.solution.failure) return steady;
  aim_at(aim.solution.command, config.track.correction_speed_dps, now);
  return steady;
}

}  // namespace firetrack::control
