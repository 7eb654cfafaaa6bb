// The water and the fires: where the jet lands (the ballistic model with
// the true robot, wind and the drifting pressure, delayed by the water's
// time of flight), what it puts on each fire, and the frames the camera
// sees.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "firetrack/sim/sim_world.hpp"

namespace firetrack::sim {
namespace {

constexpr double kTrajectorySampleS = 0.02;
constexpr double kOutletDiameterM = 0.04;
constexpr double kBreakupFraction = 0.7;

// The splash circle grows with range (the paper's §6): about 0.8 m at 20 m
// and 1.7 m at 65 m.
double splash_radius_m(double range_m) { return 0.4 + 0.02 * range_m; }

}  // namespace

double SimWorld::pressure_at(double t_s) const {
  const ScenarioWater& water = scenario_.water;
  return water.pressure_mpa *
         (1.0 + water.pressure_drift *
                    std::sin(2.0 * std::numbers::pi * t_s / water.pressure_drift_period_s));
}

const SimWorld::JetSample& SimWorld::jet_sample_at(double t_s) const {
  auto after = std::lower_bound(jet_history_.begin(), jet_history_.end(), t_s,
                                [](const JetSample& sample, double t) { return sample.t_s < t; });
  if (after == jet_history_.end()) return jet_history_.back();
  if (after == jet_history_.begin()) return *after;
  return *(after - 1);
}

bool SimWorld::flowing_at(double t_s) const { return jet_sample_at(t_s).flowing; }

void SimWorld::step_water(double t_s, double dt_s) {
  // The water landing now left the nozzle one flight time ago: iterate once
  // on the flight time, which changes little between steps.
  geometry::JetParameters parameters = jet_parameters_;
  const geometry::RobotKinematics kinematics(true_robot_);
  double flight_s = water_.flight_time_s > 0.0 ? water_.flight_time_s : 1.5;
  std::optional<geometry::JetLanding> landing;
  for (int pass = 0; pass < 2; ++pass) {
    const double exit_s = t_s - flight_s;
    parameters.pressure_mpa = pressure_at(exit_s);
    const geometry::JetBallistics jet(kinematics, parameters);
    const auto result =
        jet.trajectory(jet_sample_at(exit_s).joints, kTrajectorySampleS, trajectory_);
    if (!result) break;
    landing = *result;
    flight_s = result->flight_time_s;
  }
  water_.pressure_mpa = parameters.pressure_mpa;
  rendered_jet_.present = false;
  water_.landing = false;
  if (landing) {
    water_.flight_time_s = flight_s;
    water_.landing_m = landing->ground_m;
    water_.splash_radius_m = splash_radius_m(landing->range_m());
    water_.landing = flowing_at(t_s - flight_s);
    // The jet in the air: the trajectory's points whose water left the
    // nozzle while it was flowing (a jet just opened has not yet landed; a
    // jet just closed still falls).
    rendered_jet_.trajectory_m.clear();
    for (std::size_t k = 0; k < trajectory_.size(); ++k) {
      const double age_s = std::min(static_cast<double>(k) * kTrajectorySampleS, flight_s);
      if (flowing_at(t_s - age_s)) rendered_jet_.trajectory_m.push_back(trajectory_[k]);
    }
    rendered_jet_.present = rendered_jet_.trajectory_m.size() >= 2;
    rendered_jet_.outlet_diameter_m = kOutletDiameterM;
    rendered_jet_.breakup_fraction = kBreakupFraction;
    rendered_jet_.landing_m = water_.landing ? landing->ground_m
                              : rendered_jet_.trajectory_m.empty()
                                  ? landing->ground_m
                                  : rendered_jet_.trajectory_m.back().head<2>();
    rendered_jet_.splash_radius_m = water_.landing ? water_.splash_radius_m : 0.0;
  }

  rendered_fires_.clear();
  for (std::size_t index = 0; index < fires_.size(); ++index) {
    FireTruth& fire = fires_[index];
    const ScenarioFire& setup = scenario_.fires[index];
    if (!fire.burning && !fire.out_at_s && t_s >= setup.start_s) fire.burning = true;
    if (fire.out_at_s && setup.reignite_after_s && !fire.burning &&
        t_s >= *fire.out_at_s + *setup.reignite_after_s) {
      fire.burning = true;
      fire.dose_s = 0.0;
      fire.out_at_s.reset();
    }
    if (fire.burning && water_.landing &&
        (water_.landing_m - fire.ground_m).norm() <= water_.splash_radius_m) {
      fire.dose_s += dt_s;
      if (fire.dose_s >= setup.extinguish_dose_s) {
        fire.burning = false;
        fire.out_at_s = t_s;
      }
    }
    // Water knocks the flames down before it puts them out.
    fire.intensity =
        fire.burning ? 1.0 - 0.6 * std::min(1.0, fire.dose_s / setup.extinguish_dose_s) : 0.0;
    if (fire.burning) {
      RenderedFire rendered;
      rendered.ground_m = fire.ground_m;
      rendered.diameter_m = fire.diameter_m;
      rendered.flame_height_m = setup.flame_height_m;
      rendered.intensity = fire.intensity;
      rendered.index = static_cast<std::uint32_t>(index);
      rendered_fires_.push_back(rendered);
    }
  }
}

void SimWorld::render_frame(std::uint64_t index) {
  const RenderedView view{truth_.get(), true_joints()};
  const hal::FilterStatus filter = filter_.status();
  if (filter.position == hal::FilterPosition::ir_in) {
    renderer_.render_ir(view, rendered_fires_, index, frame_);
  } else if (filter.position == hal::FilterPosition::visible) {
    renderer_.render_visible(view, rendered_fires_, rendered_jet_, index, frame_);
  } else {
    // Toward IR, the blend goes from visible (0) to IR (1).
    double progress = filter_.progress();
    if (filter_.moving_to() == hal::FilterPosition::visible) progress = 1.0 - progress;
    renderer_.render_filter_moving(view, rendered_fires_, rendered_jet_, index, progress, frame_);
  }
}

}  // namespace firetrack::sim
