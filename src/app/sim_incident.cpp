// Runs one incident and measures it against the world's truth.

#include "firetrack/app/sim_incident.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <thread>

#include "firetrack/control/controller.hpp"
#include "firetrack/sim/sim_world.hpp"

namespace firetrack::app {
namespace {

// A truth fire and a fire the controller confirmed are the same when this
// close, m.
constexpr double kSameFireM = 3.0;
constexpr double kFinalWindowS = 10.0;

double percentile(std::vector<double> values, double share) {
  if (values.empty()) return 0.0;
  const auto index = static_cast<std::size_t>(share * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(index),
                   values.end());
  return values[index];
}

double median(std::vector<double> values) { return percentile(std::move(values), 0.5); }

struct FireTally {
  std::vector<std::pair<double, double>> errors;  // (t, landing error) while spraying it
  double spraying_after_reach_s = 0.0;
  double covered_after_reach_s = 0.0;
};

}  // namespace

control::ControlConfig control_config_for(const FiretrackConfig& config) {
  control::ControlConfig control;
  control.flame = config.vision.flame;
  control.tracker = config.vision.tracker;
  control.jet = config.vision.jet;
  return control;
}

IncidentReport run_incident(const FiretrackConfig& config, const sim::Scenario& scenario,
                            const IncidentOptions& options) {
  const auto wall_started = std::chrono::steady_clock::now();
  const control::ControlConfig control_config = control_config_for(config);
  sim::SimWiring wiring;
  wiring.alarm_active_high = control_config.fire_alarm.active_high;
  wiring.estop_active_high = control_config.estop.active_high;
  wiring.flow_active_high = control_config.water_flow.active_high;
  wiring.valve_active_high = control_config.valve_active_high;
  wiring.pump_active_high = control_config.pump_active_high;
  sim::SimWorld world(scenario, config.robot, wiring);
  const GeometryModel model(config);
  control::Controller controller(control_config, {model.localiser, model.aim_solver, model.jet},
                                 world.devices());

  IncidentReport report;
  const double alarm_s = scenario.alarm.at_s.value_or(0.0);
  const double radius_m = config.limits.monitoring_radius_m;
  std::vector<FireTally> tallies(scenario.fires.size());
  report.fires.resize(scenario.fires.size());
  for (std::size_t i = 0; i < scenario.fires.size(); ++i) {
    report.fires[i].truth_m = {scenario.fires[i].x_m, scenario.fires[i].y_m};
    report.fires[i].inside_radius = report.fires[i].truth_m.norm() <= radius_m;
  }
  std::vector<double> cycle_ms;
  std::vector<std::optional<double>> safe_at(0);
  bool reached_any = false;
  double previous_s = world.now_s();
  std::size_t reported_transitions = 0;
  double next_progress_s = 0.0;

  while (world.now_s() < scenario.duration_s) {
    controller.step();
    const double now_s = world.now_s();
    const double dt_s = now_s - previous_s;
    previous_s = now_s;
    cycle_ms.push_back(controller.status().last_cycle_ms);
    const sim::WaterTruth& water = world.water();
    const control::ControllerStatus& status = controller.status();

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
      const bool covered = water.landing && fire.burning &&
                           (water.landing_m - fire.ground_m).norm() <= water.splash_radius_m;
      any_covered |= covered;
      FireReport& out = report.fires[i];
      if (covered && !out.water_on_target_s) out.water_on_target_s = now_s - alarm_s;
      if (fire.out_at_s && !out.extinguished_s) out.extinguished_s = *fire.out_at_s - alarm_s;
    }
    if (water.valve_open) {
      report.water_released_s += dt_s;
      if (!reached_any && !any_covered) report.false_spray_s += dt_s;
    }
    reached_any |= any_covered;
    if (sprayed && water.landing) {
      const sim::FireTruth& fire = world.fires()[*sprayed];
      const double error_m = (water.landing_m - fire.ground_m).norm();
      FireReport& out = report.fires[*sprayed];
      if (!out.first_landing_error_m) out.first_landing_error_m = error_m;
      FireTally& tally = tallies[*sprayed];
      tally.errors.emplace_back(now_s, error_m);
      if (out.water_on_target_s && fire.burning) {
        tally.spraying_after_reach_s += dt_s;
        if (error_m <= water.splash_radius_m) tally.covered_after_reach_s += dt_s;
      }
    }

    // Faults: seconds from taking effect to the safe state.
    while (safe_at.size() < world.faults().size()) safe_at.emplace_back();
    for (std::size_t i = 0; i < world.faults().size(); ++i) {
      const auto safe_since = world.safe_since_s();
      if (!safe_at[i] && now_s >= world.faults()[i].at_s && safe_since) {
        safe_at[i] = std::max(*safe_since - world.faults()[i].at_s, 0.0);
      }
    }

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
      report.transitions.push_back(std::move(transition));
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
        break;
      }
    }
    const FireTally& tally = tallies[i];
    if (!tally.errors.empty()) {
      const double last_s = tally.errors.back().first;
      std::vector<double> recent;
      for (const auto& [t_s, error_m] : tally.errors) {
        if (t_s >= last_s - kFinalWindowS) recent.push_back(error_m);
      }
      out.final_landing_error_m = median(recent);
    }
    if (tally.spraying_after_reach_s > 0.0) {
      out.on_target_fraction = tally.covered_after_reach_s / tally.spraying_after_reach_s;
    }
  }
  for (std::size_t i = 0; i < world.faults().size(); ++i) {
    report.faults.push_back({std::string(sim::name(world.faults()[i].kind)),
                             world.faults()[i].at_s - alarm_s, safe_at[i]});
  }

  const bool any_inside = std::any_of(report.fires.begin(), report.fires.end(),
                                      [](const FireReport& fire) { return fire.inside_radius; });
  const bool all_inside_out =
      std::all_of(world.fires().begin(), world.fires().end(), [&](const sim::FireTruth& fire) {
        return fire.ground_m.norm() > radius_m || (!fire.burning && fire.out_at_s);
      });
  const bool any_burning = std::any_of(world.fires().begin(), world.fires().end(),
                                       [](const sim::FireTruth& fire) { return fire.burning; });
  if (!scenario.alarm.at_s) {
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
  report.frames = controller.status().frames;
  report.cycle_ms_p50 = percentile(cycle_ms, 0.5);
  report.cycle_ms_p99 = percentile(cycle_ms, 0.99);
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
        {"on_target_fraction", optional_number(fire.on_target_fraction)},
        {"extinguished_s", optional_number(fire.extinguished_s)},
    });
  }
  out["water_released_s"] = report.water_released_s;
  out["false_spray_s"] = report.false_spray_s;
  out["faults"] = nlohmann::json::array();
  for (const FaultReport& fault : report.faults) {
    out["faults"].push_back(
        {{"kind", fault.kind}, {"at_s", fault.at_s}, {"safe_s", optional_number(fault.safe_s)}});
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
  out["cycle_ms_p50"] = report.cycle_ms_p50;
  out["cycle_ms_p99"] = report.cycle_ms_p99;
  out["wall_s"] = report.wall_s;
  return out;
}

}  // namespace firetrack::app
