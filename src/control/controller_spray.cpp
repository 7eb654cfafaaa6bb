// Putting water on a fire: compensate (aim by eq 8 and 9, open the water),
// spray-track (the video closed loop), soak and verify.

#include <algorithm>
#include <cmath>
#include <sstream>

#include "firetrack/control/controller.hpp"
#include "frame_view.hpp"

namespace firetrack::control {
namespace {

constexpr double kTrajectorySampleS = 0.01;

Eigen::Vector2d median_point(std::vector<Eigen::Vector2d> points) {
  const std::size_t middle = points.size() / 2;
  auto by = [&](int axis) {
    std::nth_element(points.begin(), points.begin() + static_cast<std::ptrdiff_t>(middle),
                     points.end(),
                     [axis](const auto& a, const auto& b) { return a[axis] < b[axis]; });
    return points[middle][axis];
  };
  const double x = by(0);
  return {x, by(1)};
}

}  // namespace

void Controller::predict_jet(const geometry::JointAngles& command) {
  // Where the jet enters the image, how long the water flies and how fast
  // the range grows with elevation, from the controller's own jet model.
  std::vector<Eigen::Vector3d> points;
  nozzle_px_.reset();
  predicted_landing_m_.reset();
  const auto landing = model_.jet.trajectory(command, kTrajectorySampleS, points);
  if (landing) {
    predicted_landing_m_ = landing->ground_m;
    flight_time_s_ = landing->flight_time_s;
    for (const Eigen::Vector3d& point : points) {
      const auto projection = model_.localiser.project(point, command);
      if (projection && projection->visible) {
        nozzle_px_ = projection->pixel_px;
        break;
      }
    }
  }
  if (const auto slope = model_.jet.range_slope_m_per_deg(command); slope && *slope > 0.0) {
    range_slope_m_per_deg_ = *slope;
  }
  // The closed loop needs the fire and the landing point in view at once;
  // where they cannot be, aim open loop rather than chase nothing.
  // Test shots (maintenance) have no fire: only the landing point counts.
  const bool aiming_at_fire =
      status_.state != SupervisorState::maintenance && target_fire_ < fires_.size();
  const bool fire_in_view =
      !aiming_at_fire ||
      model_.localiser.pixel_from_ground(fires_[target_fire_].ground_m, command).has_value();
  const bool landing_in_view =
      landing && model_.localiser.pixel_from_ground(landing->ground_m, command).has_value();
  status_.open_loop = !fire_in_view || !landing_in_view || !nozzle_px_;
}

void Controller::aim_at(const geometry::JointAngles& command, double speed_dps,
                        hal::Timestamp now) {
  const double travel_deg = std::max(std::abs(command.theta1_deg - status_.joints.theta1_deg),
                                     std::abs(command.theta2_deg - status_.joints.theta2_deg));
  command_ = command;
  aim_learned_ = false;
  move_axes(command_, speed_dps);
  predict_jet(command_);
  const double settle_s = travel_deg / speed_dps +
                          config_.track.flight_time_factor * flight_time_s_ +
                          config_.track.settle_margin_s;
  aim_tracker_.aim_changed(now, settle_s);
}

void Controller::enter_compensate(std::size_t fire, hal::Timestamp now) {
  target_fire_ = fire;
  rings_since_fire_out_.reset();
  const Eigen::Vector2d target = fires_[fire].ground_m;
  status_.target_m = target;
  const geometry::AimSolution aim = model_.aim_solver.aim(target, status_.joints.theta1_deg);
  command_ = aim.command;
  // The site's learned correction (bounded by the map itself): what the
  // closed loop had to add here before, added before the first shot.
  if (!aim.failure) {
    const geometry::JointAngles learned = aim_map_.lookup(target);
    command_.theta1_deg += learned.theta1_deg;
    command_.theta2_deg += learned.theta2_deg;
  }
  aim_learned_ = false;
  move_axes(command_, config_.compensate.move_speed_dps);
  predict_jet(command_);
  request_filter(hal::FilterPosition::visible, now);
  status_.valve_open = false;
  valve_opened_at_.reset();
  water_confirmed_ = false;
}

void Controller::run_compensate(hal::Timestamp now) {
  if (alarm_cleared_ends_incident()) return;
  if (!valve_opened_at_) {
    if (!axes_on(command_, config_.compensate.on_target_tolerance_deg)) return;
    status_.pump_on = config_.compensate.use_pump;
    status_.valve_open = true;
    valve_opened_at_ = now;
    return;
  }
  if (status_.water_flow) {
    water_confirmed_ = true;
    fires_[target_fire_].water_at = now;
    std::ostringstream detail;
    detail << "aim theta1 " << command_.theta1_deg << " theta2 " << command_.theta2_deg << " deg"
           << (status_.open_loop ? ", open loop: the fire or the landing point is out of view"
                                 : "");
    if (transition(SupervisorState::spray_track, TransitionReason::water_confirmed, detail.str())) {
      enter_spray(now);
    }
  } else if (now - *valve_opened_at_ >
             hal::from_seconds(config_.compensate.flow_confirm_timeout_s)) {
    status_.fault = TransitionReason::no_water_flow;
    transition(SupervisorState::fault, TransitionReason::no_water_flow,
               "the flow switch did not confirm water after the valve opened");
  }
}

void Controller::enter_spray(hal::Timestamp now) {
  const double settle_s =
      config_.track.flight_time_factor * flight_time_s_ + config_.track.settle_margin_s;
  aim_tracker_.start(command_, now + hal::from_seconds(settle_s));
  spray_phase_ = SprayPhase::watching;
  next_ir_check_at_ = now + hal::from_seconds(config_.track.ir_check_period_s);
  absent_checks_ = 0;
  spray_started_at_ = now;
}

void Controller::observe_landing(const hal::Frame& frame) {
  if (!nozzle_px_) return;
  landing_detector_.detect(frame_view(frame), {nozzle_px_->x(), nozzle_px_->y()}, jet_detection_);
  if (!jet_detection_.found) return;
  const auto landing = model_.localiser.ground_from_pixel(
      {jet_detection_.landing_px.x, jet_detection_.landing_px.y}, joints_at(frame.captured));
  if (!landing) return;
  if (!predicted_landing_m_ ||
      (*landing - *predicted_landing_m_).norm() > config_.track.landing_gate_m) {
    return;
  }
  status_.landing_m = *landing;
  aim_tracker_.add_landing(*landing, frame.captured);
}

bool Controller::track_landing(hal::Timestamp now, const hal::Frame* frame) {
  request_filter(hal::FilterPosition::visible, now);
  const bool steady = axes_on(command_, config_.compensate.on_target_tolerance_deg);
  if (!frame || !steady || !trusted(*frame, hal::FilterPosition::visible)) return steady;
  observe_landing(*frame);
  const Eigen::Vector2d target = fires_[target_fire_].ground_m;
  if (const auto settled = aim_tracker_.settled_landing()) {
    status_.landing_error_m = (target - *settled).norm();
    learn_aim(*settled);
  }
  if (!status_.open_loop) {
    // The next correction's water is measured after the move, the flight
    // and the settling margin: the lead over which a drift is extrapolated.
    std::optional<DriftReference> drift;
    if (predicted_landing_m_) {
      const double lead_s =
          config_.track.flight_time_factor * flight_time_s_ + config_.track.settle_margin_s;
      drift = DriftReference{*predicted_landing_m_, now, lead_s};
    }
    if (const auto step = aim_tracker_.correction(target, range_slope_m_per_deg_, drift)) {
      aim_at(step->command, config_.track.correction_speed_dps, now);
      status_.corrections = aim_tracker_.corrections();
    }
  }
  return steady;
}

void Controller::learn_aim(const Eigen::Vector2d& settled_landing_m) {
  // Every settled aim teaches once, however far from the fire it landed:
  // the pair is exact where the water went. A landing point far from where
  // the jet was predicted never got this far (observe_landing's gate), and
  // the map's bound caps what a wrong sample can do to a first shot.
  if (aim_learned_) return;
  teach_aim_map(settled_landing_m);
  aim_learned_ = true;
}

void Controller::teach_aim_map(const Eigen::Vector2d& settled_landing_m) {
  // The pair (command, observed landing point): what the model's aim for
  // that very point lacks is the correction the site needs there. Taken at
  // the landing point rather than the fire, it holds however far the loop
  // still is from the fire, and for test shots aimed at no fire at all.
  const geometry::AimSolution model_aim =
      model_.aim_solver.aim(settled_landing_m, command_.theta1_deg);
  if (model_aim.failure) return;
  aim_map_.learn(settled_landing_m, {command_.theta1_deg - model_aim.command.theta1_deg,
                                     command_.theta2_deg - model_aim.command.theta2_deg});
}

void Controller::run_spray(hal::Timestamp now, const hal::Frame* frame) {
  if (alarm_cleared_ends_incident()) return;
  if (spray_phase_ == SprayPhase::ir_check) {
    ir_check(now, frame);
    return;
  }
  const bool steady = track_landing(now, frame);
  const bool fire_in_view =
      model_.localiser.pixel_from_ground(fires_[target_fire_].ground_m, status_.joints).has_value();
  if (!fire_in_view) {
    // Blind: an IR check could only report the flame absent. Spray on the
    // open-loop aim for the configured time, then turn and look.
    if (now - spray_started_at_ >= hal::from_seconds(config_.track.open_loop_check_after_s) &&
        transition(SupervisorState::verify, TransitionReason::open_loop_check,
                   "the fire is out of the camera's view at the aim")) {
      stop_water();
      enter_verify(now);
    }
    return;
  }
  if (now >= next_ir_check_at_ && steady) {
    spray_phase_ = SprayPhase::ir_check;
    ir_frames_ = 0;
    ir_hits_ = 0;
    ir_fire_m_.clear();
    request_filter(hal::FilterPosition::ir_in, now);
  }
}

void Controller::ir_check(hal::Timestamp now, const hal::Frame* frame) {
  request_filter(hal::FilterPosition::ir_in, now);
  if (!frame || !trusted(*frame, hal::FilterPosition::ir_in)) return;
  flame_detector_.detect(frame_view(*frame), flame_detection_);
  if (flame_detection_.verdict != vision::FrameVerdict::usable) return;
  ++ir_frames_;
  const Eigen::Vector2d target = fires_[target_fire_].ground_m;
  const geometry::JointAngles at_capture = joints_at(frame->captured);
  for (const vision::FlameCandidate& candidate : flame_detection_.candidates) {
    const auto ground = fire_ground(candidate, at_capture);
    if (ground && (*ground - target).norm() <= config_.track.fire_match_radius_m) {
      ++ir_hits_;
      ir_fire_m_.push_back(*ground);
      break;
    }
  }
  if (ir_frames_ < config_.track.ir_check_frames) return;
  if (ir_hits_ * 2 >= ir_frames_) {
    absent_checks_ = 0;
  } else if (++absent_checks_ >= config_.track.absent_checks_to_soak) {
    if (transition(SupervisorState::soak, TransitionReason::flame_absent)) {
      request_filter(hal::FilterPosition::visible, now);
    }
    return;
  }
  if (!ir_fire_m_.empty() && ir_hits_ * 2 >= ir_frames_) {
    // The flame's base as seen now: follow it slowly, since the water
    // hides part of the flame and shifts its base from frame to frame.
    KnownFire& fire = fires_[target_fire_];
    fire.ground_m += 0.3 * (median_point(ir_fire_m_) - fire.ground_m);
    status_.target_m = fire.ground_m;
  }
  spray_phase_ = SprayPhase::watching;
  request_filter(hal::FilterPosition::visible, now);
  next_ir_check_at_ = now + hal::from_seconds(config_.track.ir_check_period_s);
}

void Controller::run_soak(hal::Timestamp now, const hal::Frame* frame) {
  if (alarm_cleared_ends_incident()) return;
  if (now - state_since_ < hal::from_seconds(config_.soak.soak_s)) {
    // Soaking puts the water where the fire was: keep the landing on it.
    track_landing(now, frame);
    return;
  }
  stop_water();
  if (transition(SupervisorState::verify, TransitionReason::soak_complete)) enter_verify(now);
}

void Controller::stop_water() {
  status_.valve_open = false;
  status_.pump_on = false;
  water_confirmed_ = false;
}

void Controller::enter_verify(hal::Timestamp now) {
  request_filter(hal::FilterPosition::ir_in, now);
  flame_tracker_.reset();
  verify_looking_since_.reset();
  // Look from where the camera sees the fire: at the spraying aim it may
  // lie outside the view, and a flame out of view is not a flame gone.
  const Eigen::Vector2d target = fires_[target_fire_].ground_m;
  if (!model_.localiser.pixel_from_ground(target, status_.joints)) {
    command_ = view_command(target);
    move_axes(command_, config_.compensate.move_speed_dps);
  }
}

void Controller::run_verify(hal::Timestamp now, const hal::Frame* frame) {
  if (alarm_cleared_ends_incident()) return;
  request_filter(hal::FilterPosition::ir_in, now);
  const Eigen::Vector2d target = fires_[target_fire_].ground_m;
  if (!verify_looking_since_) {
    if (!azimuth_.settled || !elevation_.settled) return;
    verify_looking_since_ = now;
  }
  if (frame && trusted(*frame, hal::FilterPosition::ir_in) &&
      frame->captured >= *verify_looking_since_) {
    const cv::Mat image = frame_view(*frame);
    flame_detector_.detect(image, flame_detection_);
    if (flame_detection_.verdict == vision::FrameVerdict::usable) {
      flame_tracker_.update(flame_detection_, image.size());
      for (const vision::TrackedFlame& flame : flame_tracker_.flames()) {
        if (!flame.confirmed) continue;
        const auto ground = fire_ground(flame.latest, status_.joints);
        if (ground && (*ground - target).norm() <= config_.track.fire_match_radius_m) {
          if (transition(SupervisorState::compensate, TransitionReason::flame_reappeared)) {
            enter_compensate(target_fire_, now);
          }
          return;
        }
      }
    }
  }
  if (now - *verify_looking_since_ >= hal::from_seconds(config_.soak.verify_s)) {
    fires_[target_fire_].out = true;
    if (transition(SupervisorState::scan, TransitionReason::fire_out)) {
      rings_since_fire_out_ = 0;
      enter_scan(false);
    }
  }
}

}  // namespace firetrack::control
