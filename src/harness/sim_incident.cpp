// Runs one incident and measures it against the world's truth.

#include "firetrack/harness/sim_incident.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <sstream>
#include <thread>

#include "firetrack/app/wiring/device_factory.hpp"
#include "firetrack/app/wiring/geometry_model.hpp"
#include "firetrack/common/statistics.hpp"
#include "firetrack/control/controller.hpp"
#include "firetrack/harness/incident_pictures.hpp"
#include "firetrack/sim/sim_world.hpp"

namespace firetrack::harness {
namespace {

// A truth fire and a fire the controller confirmed are the same when this
// close, m.
constexpr double kSameFireM = 3.0;
constexpr double kFinalWindowS = 10.0;
// The first shot's landing is averaged over all the water that left the
// nozzle at the first shot's aim (the world's joints within kSameAimDeg of
// where they were when its first water left), for at most
// kFirstShotMaxS: the turbulence's wander (up to a metre, 1 to 3 Hz at
// 60 m) averages out over a few of its periods, where over one second it
// decides the figure by tenths of a metre.
constexpr double kFirstShotMaxS = 3.0;
constexpr double kSameAimDeg = 0.02;
constexpr double kRecordPeriodS = 0.1;

// The spray pattern's offsets as the controller commanded them, by time,
// kept this long: the water landing now left the nozzle a flight time ago.
constexpr double kOffsetHistoryS = 30.0;

// What the controller said it aimed at, at one time: the fire's estimate
// and the spray pattern's offset from it.
struct ReportedAim {
  double t_s = 0.0;
  Eigen::Vector2d spray_offset_m = Eigen::Vector2d::Zero();
  std::optional<Eigen::Vector2d> target_m;
  geometry::JointAngles true_joints;  // the world's, not the controller's
};

struct AimedLanding {
  double t_s = 0.0;
  Eigen::Vector2d landing_m;          // the world's
  geometry::JointAngles launched_at;  // the world's joints when that water left the nozzle
  // The spray pattern's offset the water was aimed with, as the controller
  // reported it, and the part of it taken off the landing (aimed_landing_m):
  // all of it where it aimed inside the fire's true burning area, none
  // where it aimed outside.
  Eigen::Vector2d spray_offset_m;
  Eigen::Vector2d offset_taken_off_m;
};

struct FireTally {
  // While spraying it.
  std::vector<AimedLanding> landings;
  // The on-target share's clock starts where the established water first
  // covers the fire, the same water it counts: not where the pump's run-up
  // water swept over it on its way out (crosswind.toml with the water-off
  // reference on: one 0.04 s touch 3.2 s before the aim converged).
  bool established_reached = false;
  double spraying_after_reach_s = 0.0;
  double covered_after_reach_s = 0.0;
};

// The part of a reported spray offset that a landing is taken less of: all
// of it where the point it aimed at (the fire's estimate plus the offset)
// lies inside the fire's true burning area, none where it lies outside, or
// where the controller named no target. A sweep aims at the rim of a fire
// on purpose; an offset that puts the water off the fire is a miss, and a
// controller that called its own error an offset would otherwise look
// accurate.
Eigen::Vector2d offset_taken_off_m(const Eigen::Vector2d& spray_offset_m,
                                   const std::optional<Eigen::Vector2d>& target_m,
                                   const Eigen::Vector2d& fire_centre_m, double fire_radius_m) {
  if (!target_m) return Eigen::Vector2d::Zero();
  const bool inside = (*target_m + spray_offset_m - fire_centre_m).norm() <= fire_radius_m;
  return inside ? spray_offset_m : Eigen::Vector2d::Zero();
}

// A ground circle's image: its centre's pixel and its radius in pixels.
std::optional<FrameMarks::Circle> image_circle(const sim::SimWorld& world,
                                               const Eigen::Vector2d& centre_m, double radius_m) {
  const geometry::JointAngles joints = world.true_joints();
  const auto centre = world.true_camera().pixel_from_ground(centre_m, joints);
  if (!centre) return std::nullopt;
  FrameMarks::Circle circle{{centre->x(), centre->y()}, 0.0};
  const Eigen::Vector2d along = centre_m.norm() > 1e-6
                                    ? Eigen::Vector2d(-centre_m.y(), centre_m.x()).normalized()
                                    : Eigen::Vector2d::UnitX();
  if (const auto edge =
          world.true_camera().pixel_from_ground(centre_m + radius_m * along, joints)) {
    circle.radius_px = (*edge - *centre).norm();
  }
  return circle;
}

// The last frame annotated with the truth and with the controller's
// detections of that frame's kind (flames on IR frames, the jet on visible).
FrameMarks frame_marks(const sim::SimWorld& world, const control::Controller& controller) {
  FrameMarks marks;
  for (const sim::FireTruth& fire : world.fires()) {
    if (!fire.burning) continue;
    if (auto circle = image_circle(world, fire.ground_m, 0.5 * fire.diameter_m)) {
      marks.fires_truth.push_back(*circle);
    }
  }
  const sim::WaterTruth& water = world.water();
  if (water.landing)
    marks.landing_truth = image_circle(world, water.landing_m, water.splash_radius_m);
  if (world.last_frame().channels() == 1) {
    for (const vision::FlameCandidate& flame : controller.last_flames().candidates) {
      marks.flames_seen.push_back(flame.bbox_px);
    }
  } else {
    const vision::JetDetection& jet = controller.last_jet();
    if (jet.found) {
      marks.jet_seen.assign(jet.points.begin(), jet.points.end());
      marks.landing_seen = jet.landing_px;
    }
    if (const auto& nozzle = controller.predicted_nozzle_px()) {
      marks.nozzle_expected = cv::Point2d(nozzle->x(), nozzle->y());
    }
  }
  return marks;
}

// A picture to take a little later, once the splash has formed.
struct PendingShot {
  double due_s = 0.0;
  std::string name;
  std::string caption;
};

}  // namespace

IncidentReport run_incident(const app::FiretrackConfig& config, const sim::Scenario& scenario,
                            const IncidentOptions& options) {
  const auto wall_started = std::chrono::steady_clock::now();
  const control::ControlConfig& control_config = config.control;
  sim::SimWorld world(scenario, config.robot, app::sim_wiring(control_config));
  const app::GeometryModel model(config);
  control::Controller controller(control_config, {model.localiser, model.aim_solver, model.jet},
                                 world.devices());
  // The jet first: the map's corrections are relative to it.
  if (options.jet_shots) controller.jet_learning().restore(*options.jet_shots);
  if (options.aim_map) controller.aim_map() = *options.aim_map;

  IncidentReport report;
  // One incident: the first alarm's.
  const double alarm_s = scenario.alarms.empty() ? 0.0 : scenario.alarms.front().at_s;
  const double radius_m = config.limits.monitoring_radius_m;
  std::vector<FireTally> tallies(scenario.fires.size());
  report.fires.resize(scenario.fires.size());
  for (std::size_t i = 0; i < scenario.fires.size(); ++i) {
    report.fires[i].truth_m = {scenario.fires[i].x_m, scenario.fires[i].y_m};
    report.fires[i].inside_radius = report.fires[i].truth_m.norm() <= radius_m;
  }
  std::vector<double> cycle_ms;
  std::vector<std::optional<double>> safe_at(0);
  std::vector<bool> flowing_at(0);
  bool water_flowing_before = world.water().flowing;
  bool reached_any = false;
  double previous_s = world.now_s();
  std::size_t reported_transitions = 0;
  double next_progress_s = 0.0;
  std::optional<IncidentPictures> pictures;
  if (options.record_dir) pictures.emplace(*options.record_dir);
  // Every established landing on a fire being sprayed, with what the
  // controller believed then: the way to see, trial by trial, whether an
  // error is the estimate's, the landing detector's or the loop's.
  std::ofstream landings_csv;
  if (options.record_dir) {
    landings_csv.open(*options.record_dir / "landings.csv");
    landings_csv << "t_s,state,fire,landing_x_m,landing_y_m,offset_taken_x_m,offset_taken_y_m,"
                    "estimate_x_m,estimate_y_m,found_x_m,found_y_m\n";
  }
  double next_record_s = 0.0;
  std::vector<PendingShot> pending_shots;
  LandingMeasurementTally landing_measurement;
  std::vector<double> found_landing_error_m;
  std::optional<Eigen::Vector2d> last_found_landing_m;
  std::deque<ReportedAim> reported_aims;
  const auto reported_aim_at = [&](double t_s) -> ReportedAim {
    ReportedAim aim;
    for (const ReportedAim& reported : reported_aims) {
      if (reported.t_s > t_s) break;
      aim = reported;
    }
    return aim;
  };
  auto take_picture = [&](const std::string& name, const std::string& caption) {
    if (pictures) {
      pictures->save_frame(name, caption, world.last_frame(), frame_marks(world, controller));
    }
  };

  while (world.now_s() < scenario.duration_s) {
    controller.step();
    const double now_s = world.now_s();
    const double dt_s = now_s - previous_s;
    previous_s = now_s;
    cycle_ms.push_back(controller.status().last_cycle_ms);
    const sim::WaterTruth& water = world.water();
    const control::ControllerStatus& status = controller.status();
    landing_measurement.observe(controller, water);
    reported_aims.push_back({now_s,
                             options.reported_spray_offset ? options.reported_spray_offset(status)
                                                           : status.spray_offset_m,
                             status.target_m, world.true_joints()});
    while (reported_aims.front().t_s < now_s - kOffsetHistoryS) reported_aims.pop_front();

    // Which truth fire the controller is spraying: the one nearest its target.
    std::optional<std::size_t> sprayed;
    if (status.target_m) {
      double best = kSameFireM;
      for (std::size_t i = 0; i < world.fires().size(); ++i) {
        const double distance = (world.fires()[i].ground_m - *status.target_m).norm();
        if (distance <= best) {
          best = distance;
          sprayed = i;
        }
      }
    }
    bool any_covered = false;
    for (std::size_t i = 0; i < world.fires().size(); ++i) {
      const sim::FireTruth& fire = world.fires()[i];
      // On target: the water falls on the fire, by the world's own cells
      // (any part of its area getting water now) or the splash over its
      // centre. Water on the rim of an area fire, where a sweep puts it, is
      // water on the fire, not off it.
      const bool covered = water.landing && fire.burning &&
                           (fire.wetted_fraction > 0.0 ||
                            (water.landing_m - fire.ground_m).norm() <= water.splash_radius_m);
      any_covered |= covered;
      FireReport& out = report.fires[i];
      if (covered && !out.water_on_target_s) {
        out.water_on_target_s = now_s - alarm_s;
        pending_shots.push_back({now_s + 0.5, "fire" + std::to_string(i + 1) + "_on_target",
                                 "fire " + std::to_string(i + 1) + ": the water on the fire"});
      }
      if (fire.out_at_s && !out.extinguished_s) out.extinguished_s = *fire.out_at_s - alarm_s;
    }
    if (sprayed && water.valve_open && !report.fires[*sprayed].first_water_s) {
      report.fires[*sprayed].first_water_s = now_s - alarm_s;
    }
    const bool any_fire_burning =
        std::any_of(world.fires().begin(), world.fires().end(),
                    [](const sim::FireTruth& fire) { return fire.burning; });
    if (water.valve_open) {
      report.water_released_s += dt_s;
      if (!reached_any && !any_covered) report.false_spray_s += dt_s;
      if (!any_covered && any_fire_burning) report.off_target_water_s += dt_s;
    }
    reached_any |= any_covered;
    const bool spraying_now = status.state == control::SupervisorState::spray_track ||
                              status.state == control::SupervisorState::soak;
    if (spraying_now && status.landing_m && status.landing_m != last_found_landing_m &&
        water.landing) {
      found_landing_error_m.push_back((*status.landing_m - water.landing_m).norm());
    }
    last_found_landing_m = status.landing_m;
    if (spraying_now) {
      const std::string mode(control::name(status.view_mode));
      if (std::find(report.view_modes.begin(), report.view_modes.end(), mode) ==
          report.view_modes.end()) {
        report.view_modes.push_back(mode);
      }
    }
    // Landing errors are the established jet's: water that left the nozzle
    // with the pump at full speed and the valve fully open, not the short
    // water of the pump's run-up or of the valve's stroke, open or shut.
    if (sprayed && water.landing && water.landing_established) {
      const sim::FireTruth& fire = world.fires()[*sprayed];
      const double error_m = (water.landing_m - fire.ground_m).norm();
      FireTally& tally = tallies[*sprayed];
      if (tally.landings.empty()) {
        pending_shots.push_back(
            {now_s + 0.5, "fire" + std::to_string(*sprayed + 1) + "_first_shot",
             "fire " + std::to_string(*sprayed + 1) + ": the first shot has landed"});
      }
      const ReportedAim aim = reported_aim_at(now_s - water.flight_time_s);
      tally.landings.push_back({now_s, water.landing_m, aim.true_joints, aim.spray_offset_m,
                                offset_taken_off_m(aim.spray_offset_m, aim.target_m, fire.ground_m,
                                                   0.5 * fire.diameter_m)});
      if (landings_csv.is_open()) {
        const AimedLanding& landing = tally.landings.back();
        const auto either = [](const std::optional<Eigen::Vector2d>& point, int axis) {
          return point ? std::to_string((*point)[axis]) : std::string();
        };
        landings_csv << now_s - alarm_s << ',' << control::name(status.state) << ',' << *sprayed + 1
                     << ',' << landing.landing_m.x() << ',' << landing.landing_m.y() << ','
                     << landing.offset_taken_off_m.x() << ',' << landing.offset_taken_off_m.y()
                     << ',' << either(aim.target_m, 0) << ',' << either(aim.target_m, 1) << ','
                     << either(status.landing_m, 0) << ',' << either(status.landing_m, 1) << '\n';
      }
      const bool covered = fire.wetted_fraction > 0.0 || error_m <= water.splash_radius_m;
      tally.established_reached |= covered && fire.burning;
      if (tally.established_reached && fire.burning) {
        tally.spraying_after_reach_s += dt_s;
        if (covered) tally.covered_after_reach_s += dt_s;
      }
    }

    // Faults: seconds from taking effect to the safe state.
    while (safe_at.size() < world.faults().size()) {
      safe_at.emplace_back();
      flowing_at.push_back(water_flowing_before);
    }
    water_flowing_before = water.flowing;
    for (std::size_t i = 0; i < world.faults().size(); ++i) {
      const auto safe_since = world.safe_since_s();
      if (!safe_at[i] && now_s >= world.faults()[i].at_s && safe_since) {
        safe_at[i] = std::max(*safe_since - world.faults()[i].at_s, 0.0);
      }
    }

    reported_transitions = std::max(reported_transitions, controller.transitions().first());
    for (; reported_transitions < controller.transitions().size(); ++reported_transitions) {
      const control::TransitionRecord& record = controller.transitions()[reported_transitions];
      TransitionReport transition{hal::seconds(record.at.time_since_epoch()) - alarm_s,
                                  std::string(control::name(record.from)),
                                  std::string(control::name(record.to)),
                                  std::string(control::name(record.reason)), record.detail};
      if (options.progress) {
        std::ostringstream line;
        line.precision(3);
        line << std::fixed << "t=" << transition.t_s << " s  " << transition.from << " -> "
             << transition.to << " (" << transition.reason
             << (transition.detail.empty() ? "" : ": " + transition.detail) << ")";
        options.progress(line.str());
      }
      if (record.reason == control::TransitionReason::fire_confirmed && sprayed) {
        std::ostringstream caption;
        caption.precision(2);
        caption << std::fixed << "fire " << *sprayed + 1 << " confirmed at t = " << transition.t_s
                << " s: " << transition.detail;
        take_picture("fire" + std::to_string(*sprayed + 1) + "_detected", caption.str());
      }
      report.transitions.push_back(std::move(transition));
    }
    if (pictures) {
      for (auto shot = pending_shots.begin(); shot != pending_shots.end();) {
        if (now_s < shot->due_s) {
          ++shot;
          continue;
        }
        take_picture(shot->name, shot->caption);
        shot = pending_shots.erase(shot);
      }
      if (now_s >= next_record_s) {
        next_record_s = now_s + kRecordPeriodS;
        const bool spraying = status.state == control::SupervisorState::spray_track ||
                              status.state == control::SupervisorState::soak;
        pictures->add_sample({now_s - alarm_s,
                              water.landing ? std::optional(water.landing_m) : std::nullopt,
                              water.splash_radius_m, spraying ? status.landing_m : std::nullopt});
      }
    }
    if (options.progress && now_s >= next_progress_s) {
      next_progress_s = now_s + 5.0;
      std::ostringstream line;
      line.precision(2);
      line << std::fixed << "t=" << now_s - alarm_s << " s  " << control::name(status.state)
           << "  theta1 " << status.joints.theta1_deg << "  theta2 " << status.joints.theta2_deg;
      if (sprayed && water.landing) {
        line << "  landing error " << (water.landing_m - world.fires()[*sprayed].ground_m).norm()
             << " m";
      }
      options.progress(line.str());
    }
    if (options.realtime) {
      const auto due =
          wall_started + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(now_s));
      std::this_thread::sleep_until(due);
    }
  }

  for (std::size_t i = 0; i < report.fires.size(); ++i) {
    FireReport& out = report.fires[i];
    for (const control::KnownFire& known : controller.fires()) {
      if ((known.ground_m - out.truth_m).norm() <= kSameFireM) {
        out.estimate_m = known.ground_m;
        out.localisation_error_m = (known.ground_m - out.truth_m).norm();
        out.detected_s = hal::seconds(known.confirmed_at.time_since_epoch()) - alarm_s;
        out.out_of_reach = known.out_of_reach;
        if (known.out_of_reach_at) {
          out.out_of_reach_s = hal::seconds(known.out_of_reach_at->time_since_epoch()) - alarm_s;
        }
        break;
      }
    }
    const FireTally& tally = tallies[i];
    if (!tally.landings.empty()) {
      // Where the water lands on average over a window: the aim's error,
      // not the turbulence's wander about it (the world's landing point
      // moves by tens of centimetres a few times a second, which no aim can
      // follow and the fire sees averaged).
      // Each landing less the offset it was aimed with where that aimed
      // inside the fire, so that a sweep is measured as the aim of its
      // centre; the mean reported offset, and the share of landings whose
      // offset aimed outside the fire and so counted as error.
      struct WindowMeans {
        double error_m = 0.0;
        double reported_offset_m = 0.0;
        double offset_outside_share = 0.0;
      };
      const auto mean_over = [&](double from_s, double to_s) {
        Eigen::Vector2d aimed_sum = Eigen::Vector2d::Zero();
        Eigen::Vector2d offset_sum = Eigen::Vector2d::Zero();
        int count = 0;
        int outside = 0;
        for (const AimedLanding& landing : tally.landings) {
          if (landing.t_s < from_s || landing.t_s > to_s) continue;
          aimed_sum += landing.landing_m - landing.offset_taken_off_m;
          offset_sum += landing.spray_offset_m;
          if (landing.offset_taken_off_m != landing.spray_offset_m) ++outside;
          ++count;
        }
        return WindowMeans{(aimed_sum / count - out.truth_m).norm(), (offset_sum / count).norm(),
                           static_cast<double>(outside) / count};
      };
      const double first_s = tally.landings.front().t_s;
      const double last_s = tally.landings.back().t_s;
      const geometry::JointAngles first_aim = tally.landings.front().launched_at;
      // Until the aim first moved: water launched after that is not the
      // first shot's, even where a later aim came back near it.
      double first_shot_end_s = first_s + kFirstShotMaxS;
      for (const AimedLanding& landing : tally.landings) {
        if (landing.t_s > first_shot_end_s) break;
        if (std::abs(landing.launched_at.theta1_deg - first_aim.theta1_deg) > kSameAimDeg ||
            std::abs(landing.launched_at.theta2_deg - first_aim.theta2_deg) > kSameAimDeg) {
          first_shot_end_s = landing.t_s - 1e-9;
          break;
        }
      }
      out.first_landing_error_m = mean_over(first_s, first_shot_end_s).error_m;
      const WindowMeans final_window = mean_over(last_s - kFinalWindowS, last_s);
      out.final_landing_error_m = final_window.error_m;
      out.final_spray_offset_m = final_window.reported_offset_m;
      out.final_offset_outside_share = final_window.offset_outside_share;
    }
    if (tally.spraying_after_reach_s > 0.0) {
      out.on_target_fraction = tally.covered_after_reach_s / tally.spraying_after_reach_s;
    }
  }
  for (std::size_t i = 0; i < world.faults().size(); ++i) {
    FaultReport fault;
    fault.kind = std::string(sim::name(world.faults()[i].kind));
    fault.at_s = world.faults()[i].at_s - alarm_s;
    fault.safe_s = safe_at[i];
    const double at_s = world.faults()[i].at_s;
    if (const auto safe_since = world.safe_since_s()) {
      fault.safe_to_end_s = std::max(*safe_since - at_s, 0.0);
      if (const auto still_since = world.axes_still_since_s()) {
        fault.still_to_end_s = std::max(std::max(*safe_since, *still_since) - at_s, 0.0);
      }
    }
    fault.water_flowing = i < flowing_at.size() && flowing_at[i];
    fault.mid_travel_s = world.faults()[i].filter_mid_travel_s;
    report.faults.push_back(std::move(fault));
  }

  const bool any_inside = std::any_of(report.fires.begin(), report.fires.end(),
                                      [](const FireReport& fire) { return fire.inside_radius; });
  const bool all_inside_out =
      std::all_of(world.fires().begin(), world.fires().end(), [&](const sim::FireTruth& fire) {
        return fire.ground_m.norm() > radius_m || (!fire.burning && fire.out_at_s);
      });
  const bool any_burning = std::any_of(world.fires().begin(), world.fires().end(),
                                       [](const sim::FireTruth& fire) { return fire.burning; });
  if (scenario.alarms.empty()) {
    report.outcome = "no_alarm";
  } else if (controller.state() == control::SupervisorState::fault) {
    report.outcome = "fault";
  } else if (any_inside && all_inside_out) {
    report.outcome = "extinguished";
  } else if (any_burning) {
    report.outcome = "burning";
  } else {
    report.outcome = "no_fire_found";
  }
  if (pictures) {
    std::vector<PictureFire> fires;
    for (std::size_t i = 0; i < world.fires().size(); ++i) {
      fires.push_back({world.fires()[i].ground_m, world.fires()[i].diameter_m,
                       report.fires[i].estimate_m, world.fires()[i].burning});
    }
    report.recorded = pictures->finish(fires, "outcome: " + report.outcome);
  }
  if (options.aim_map) *options.aim_map = controller.aim_map();
  if (options.jet_shots) *options.jet_shots = controller.jet_learning().shots();
  report.frames = controller.status().frames;
  report.landing_measurement = landing_measurement.report();
  report.landings_found = found_landing_error_m.size();
  report.found_landing_error_m_median = percentile(found_landing_error_m, 0.5);
  report.found_landing_error_m_p90 = percentile(found_landing_error_m, 0.9);
  report.illegal_transitions = controller.status().illegal_transitions;
  report.cycle_ms_p50 = percentile(cycle_ms, 0.5).value_or(0.0);
  report.cycle_ms_p99 = percentile(cycle_ms, 0.99).value_or(0.0);
  report.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_started).count();
  return report;
}

namespace {

nlohmann::json optional_number(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json point(const Eigen::Vector2d& p) { return nlohmann::json::array({p.x(), p.y()}); }

}  // namespace

nlohmann::json to_json(const IncidentReport& report) {
  nlohmann::json out;
  out["outcome"] = report.outcome;
  out["fires"] = nlohmann::json::array();
  for (const FireReport& fire : report.fires) {
    out["fires"].push_back({
        {"truth_m", point(fire.truth_m)},
        {"inside_radius", fire.inside_radius},
        {"estimate_m", fire.estimate_m ? point(*fire.estimate_m) : nlohmann::json(nullptr)},
        {"localisation_error_m", optional_number(fire.localisation_error_m)},
        {"detected_s", optional_number(fire.detected_s)},
        {"water_on_target_s", optional_number(fire.water_on_target_s)},
        {"first_landing_error_m", optional_number(fire.first_landing_error_m)},
        {"final_landing_error_m", optional_number(fire.final_landing_error_m)},
        {"final_spray_offset_m", optional_number(fire.final_spray_offset_m)},
        {"final_offset_outside_share", optional_number(fire.final_offset_outside_share)},
        {"on_target_fraction", optional_number(fire.on_target_fraction)},
        {"extinguished_s", optional_number(fire.extinguished_s)},
        {"first_water_s", optional_number(fire.first_water_s)},
        {"out_of_reach", fire.out_of_reach},
        {"out_of_reach_s", optional_number(fire.out_of_reach_s)},
    });
  }
  out["water_released_s"] = report.water_released_s;
  out["false_spray_s"] = report.false_spray_s;
  out["off_target_water_s"] = report.off_target_water_s;
  out["faults"] = nlohmann::json::array();
  for (const FaultReport& fault : report.faults) {
    out["faults"].push_back({{"kind", fault.kind},
                             {"at_s", fault.at_s},
                             {"safe_s", optional_number(fault.safe_s)},
                             {"safe_to_end_s", optional_number(fault.safe_to_end_s)},
                             {"still_to_end_s", optional_number(fault.still_to_end_s)},
                             {"water_flowing", fault.water_flowing},
                             {"mid_travel_s", optional_number(fault.mid_travel_s)}});
  }
  out["transitions"] = nlohmann::json::array();
  for (const TransitionReport& transition : report.transitions) {
    out["transitions"].push_back({{"t_s", transition.t_s},
                                  {"from", transition.from},
                                  {"to", transition.to},
                                  {"reason", transition.reason},
                                  {"detail", transition.detail}});
  }
  out["frames"] = report.frames;
  out["landing_measurement"] = to_json(report.landing_measurement);
  out["landings_found"] = report.landings_found;
  out["found_landing_error_m_median"] = optional_number(report.found_landing_error_m_median);
  out["found_landing_error_m_p90"] = optional_number(report.found_landing_error_m_p90);
  out["view_modes"] = report.view_modes;
  out["illegal_transitions"] = report.illegal_transitions;
  out["cycle_ms_p50"] = report.cycle_ms_p50;
  out["cycle_ms_p99"] = report.cycle_ms_p99;
  out["wall_s"] = report.wall_s;
  return out;
}

}  // namespace firetrack::harness
