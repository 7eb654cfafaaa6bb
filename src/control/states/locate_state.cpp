// Locate: stopped on a candidate (or turned straight from the sweep), look
// at it straight, confirm it over frames, localise its base (eq 1 to 7) and
// choose what to spray.

#include <algorithm>

#include "describe_point.hpp"
#include "firetrack/control/radius_rule.hpp"
#include "firetrack/control/states.hpp"
#include "frame_view.hpp"

namespace firetrack::control {

void LocateState::enter(MissionContext& mission, hal::Timestamp) {
  if (mission.config.locate.stop_first) {
    mission.halt_axes();
  } else {
    // Straight from the sweep to the view of the candidate: the drives
    // take a new set-point while moving.
    turn_to_view(mission);
  }
  mission.vision.flame_tracker.reset();
}

void LocateState::turn_to_view(MissionContext& mission) {
  mission.command = mission.view_command(candidate_m_);
  mission.move_axes(mission.command, mission.config.compensate.move_speed_dps);
  aimed_ = true;
}

std::optional<Next> LocateState::step(MissionContext& mission, const Cycle& cycle) {
  const hal::Timestamp now = cycle.now;
  mission.request_filter(hal::FilterPosition::ir_in, now);
  if (!aimed_) {
    if (!mission.axes_settled()) return std::nullopt;
    turn_to_view(mission);
    mission.vision.flame_tracker.reset();
    return std::nullopt;
  }
  const hal::Frame* frame = cycle.frame;
  if (!mission.axes_on(mission.command, 0.2) || !frame ||
      !mission.trusted(*frame, hal::FilterPosition::ir_in)) {
    return std::nullopt;
  }
  const cv::Mat image = frame_view(*frame);
  mission.detect_flames(image, mission.status.joints);
  if (mission.vision.flames.verdict != vision::FrameVerdict::usable) return std::nullopt;
  mission.vision.flame_tracker.update(mission.vision.flames, image.size());
  ++frames_;

  const LocateConfig& locate = mission.config.locate;
  const vision::TrackedFlame* chosen = nullptr;
  std::optional<Eigen::Vector2d> chosen_m;
  double chosen_width_m = 0.0;
  for (const vision::TrackedFlame& flame : mission.vision.flame_tracker.flames()) {
    if (!flame.confirmed) continue;
    const auto base = mission.fire_base(flame.latest, mission.status.joints);
    if (!base) continue;
    const std::optional<Eigen::Vector2d> ground = base->centre_m;
    if (mission.ignored_at(*ground, now)) continue;
    const bool better = !chosen || (locate.choice == FireChoice::largest_first
                                        ? flame.latest.area_px > chosen->latest.area_px
                                        : ground->norm() < chosen_m->norm());
    if (better) {
      chosen = &flame;
      chosen_m = *ground;
      chosen_width_m = base->width_m;
    }
  }
  if (!chosen) {
    if (frames_ < locate.max_confirm_frames) return std::nullopt;
    mission.ignored.add(candidate_m_, now + hal::from_seconds(locate.retry_rejected_after_s));
    return Next{ScanState(ScanState::Start::resume), TransitionReason::candidate_rejected,
                "no confirmed flame near " + describe_point(candidate_m_)};
  }
  KnownFire fire;
  fire.ground_m = *chosen_m;
  fire.confirmed_at = now;
  fire.base_width_m = std::min(chosen_width_m, mission.config.sweep.max_fire_diameter_m);
  // Inside where any of what burns is, allowing for the localisation's
  // error at the radius: a fire on the radius is localised to a metre or
  // two at that range, and its near part is the area's.
  fire.inside_radius = inside_monitoring_radius(
      chosen_m->norm(), 0.5 * fire.base_width_m,
      mission.model.aim_solver.limits().monitoring_radius_m,
      mission.model.localiser.kinematics().geometry().height_m, locate.radius_tolerance_deg);
  const geometry::AimSolution aim = mission.model.aim_solver.aim(mission.within_radius(*chosen_m),
                                                                 mission.status.joints.theta1_deg);
  fire.reachable = aim.reachable();
  // Beyond what the learned jet reaches (test shots or an earlier incident
  // taught it): known before any water.
  if (fire.inside_radius && fire.reachable && mission.beyond_reach(*chosen_m)) {
    fire.out_of_reach = true;
    fire.out_of_reach_at = now;
    if (mission.config.reach.beyond_reach == BeyondReach::report) fire.reachable = false;
  }
  mission.fires.push_back(fire);
  if (fire.out_of_reach && !fire.reachable) {
    mission.ignored.add(*chosen_m, hal::Timestamp::max());
    return Next{ScanState(ScanState::Start::resume), TransitionReason::fire_out_of_reach,
                "fire at " + describe_point(*chosen_m) + ", beyond the jet's reach"};
  }
  if (!fire.inside_radius || !fire.reachable) {
    // A fire that cannot be sprayed stays ignored for the whole incident.
    mission.ignored.add(*chosen_m, hal::Timestamp::max());
    const TransitionReason reason = !fire.inside_radius ? TransitionReason::fire_outside_radius
                                                        : TransitionReason::fire_unreachable;
    return Next{ScanState(ScanState::Start::resume), reason,
                "fire at " + describe_point(*chosen_m)};
  }
  return Next{CompensateState(mission.fires.size() - 1), TransitionReason::fire_confirmed,
              "fire at " + describe_point(*chosen_m)};
}

}  // namespace firetrack::control
