// Scan: the paper's sweep (Fig 2), ring by ring through the IR filter,
// until a flame candidate stops it.

#include <algorithm>
#include <cmath>

#include "describe_point.hpp"
#include "firetrack/control/states.hpp"
#include "frame_view.hpp"

namespace firetrack::control {

void ScanState::enter(MissionContext& mission, hal::Timestamp) {
  // Scanning, the robot deals with no fire: a fire just out, or a
  // candidate rejected, leaves no position behind for the BMS to read.
  mission.forget_target();
  ScanProgress& scan = mission.scan;
  if (start_ == Start::new_incident) {
    scan.rings_since_fire_out.reset();
    mission.fires.clear();
    mission.ignored.clear();
  } else if (start_ == Start::after_fire_out) {
    scan.rings_since_fire_out = 0;
  }
  if (start_ != Start::resume) {
    scan.turn = 0;
    // Sweep from where joint 1 is toward the nearer end of the ring. With
    // turns = after_dwell, then back over the whole ring (looking all the
    // way, rather than first turning to an end without looking); otherwise
    // on to the next ring, the part left behind swept in the next round.
    const ScanRing& ring = mission.plan.ring_in_turn(0);
    const double azimuth_deg = mission.read.azimuth.position_deg;
    const double to_max_deg = std::abs(azimuth_deg - ring.sweep_max_deg);
    const double to_min_deg = std::abs(azimuth_deg - ring.sweep_min_deg);
    scan.sweep_forward = to_max_deg <= to_min_deg;
    if (mission.config.scan.turns == ScanTurns::after_dwell) {
      // Already at an end: the whole ring lies toward the other one.
      constexpr double kAtAnEndDeg = 1.0;
      const bool at_an_end = std::min(to_max_deg, to_min_deg) <= kAtAnEndDeg;
      scan.ring_started_part_way = !at_an_end;
      if (at_an_end) scan.sweep_forward = !scan.sweep_forward;
    }
  }
  position_on_ring(mission);
}

void ScanState::position_on_ring(MissionContext& mission) {
  phase_ = Phase::positioning;
  const ScanRing& ring = mission.plan.ring_in_turn(mission.scan.turn);
  const double start_deg =
      std::clamp(mission.read.azimuth.position_deg, ring.sweep_min_deg, ring.sweep_max_deg);
  mission.command = {start_deg, ring.theta2_joint_deg};
  mission.move_axes(mission.command, mission.config.compensate.move_speed_dps);
  mission.vision.flame_tracker.reset();
}

std::optional<Next> ScanState::step(MissionContext& mission, const Cycle& cycle) {
  mission.request_filter(hal::FilterPosition::ir_in, cycle.now);
  ScanProgress& scan = mission.scan;
  const ScanPlan& plan = mission.plan;
  const ScanRing& ring = plan.ring_in_turn(scan.turn);
  const double end_deg = scan.sweep_forward ? ring.sweep_max_deg : ring.sweep_min_deg;
  if (phase_ == Phase::positioning) {
    if (mission.axes_on(mission.command, 0.2)) {
      phase_ = Phase::sweeping;
      mission.command.theta1_deg = end_deg;
      mission.devices.azimuth.move_to(end_deg, ring.sweep_speed_dps);
    }
    return std::nullopt;
  }
  const hal::Frame* frame = cycle.frame;
  if (frame && mission.trusted(*frame, hal::FilterPosition::ir_in)) {
    const geometry::JointAngles at_capture = mission.joints_at(frame->captured);
    mission.detect_flames(frame_view(*frame), at_capture);
    for (const vision::FlameCandidate& candidate : mission.vision.flames.candidates) {
      const auto ground = mission.model.localiser.ground_from_pixel(
          {candidate.bottom_px.x, candidate.bottom_px.y}, at_capture);
      if (!ground || mission.ignored_at(*ground, cycle.now)) continue;
      return Next{LocateState(*ground), TransitionReason::flame_candidate,
                  "at " + describe_point(*ground)};
    }
  }
  if (mission.axes_on(mission.command, 0.5)) {
    scan.sweep_forward = !scan.sweep_forward;
    if (scan.ring_started_part_way) {
      // Back over the part just swept to the ring's other end.
      scan.ring_started_part_way = false;
      position_on_ring(mission);
      return std::nullopt;
    }
    // This ring is done: the next one, sweeping back; after the last,
    // start the round again while the alarm lasts.
    scan.turn = (scan.turn + 1) % plan.rings.size();
    // Rings swept whole cover the area in one round; otherwise the first
    // one started part way needs one ring more.
    const std::size_t rings_to_cover = mission.config.scan.turns == ScanTurns::after_dwell
                                           ? plan.rings.size()
                                           : plan.rings.size() + 1;
    if (scan.rings_since_fire_out && ++*scan.rings_since_fire_out >= rings_to_cover &&
        mission.config.incident.after_fires_out == AfterFiresOut::idle) {
      return Next{IdleState(true), TransitionReason::fires_out,
                  "a full scan found no further fire"};
    }
    position_on_ring(mission);
  }
  return std::nullopt;
}

}  // namespace firetrack::control
