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
// Water arriving less often than this is no longer a landing jet, s.
constexpr double kLandingGapS = 0.1;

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
  // Water is followed as parcels: each step's water leaves the nozzle with
  // the joints and the pressure of that moment and lands one time of flight
  // later. The landing point now is where the latest parcel to arrive came
  // down, so an aim change reaches the ground a time of flight later, and a
  // jet just closed still falls.
  const bool flowing_now = flowing_at(t_s);
  water_.pressure_mpa = pressure_at(t_s);
  // The trajectory leaving now: the next parcel, and the jet drawn in the
  // air while any water is out. Nothing to fly with the valve long closed.
  std::optional<geometry::JetLanding> leaving;
  if (flowing_now || !parcels_.empty()) {
    geometry::JetParameters parameters = jet_parameters_;
    parameters.pressure_mpa = water_.pressure_mpa;
    const geometry::JetBallistics jet(geometry::RobotKinematics(true_robot_), parameters);
    if (const auto result = jet.trajectory(true_joints(), kTrajectorySampleS, trajectory_)) {
      leaving = *result;
      if (flowing_now) {
        parcels_.push_back({t_s + result->flight_time_s, result->ground_m, result->flight_time_s});
      }
    }
  }
  // Landing times need not increase with emission (a lowered nozzle's water
  // overtakes the water still in the air): take the latest to have landed.
  std::optional<WaterParcel> landed;
  for (auto parcel = parcels_.begin(); parcel != parcels_.end();) {
    if (parcel->lands_s > t_s) {
      ++parcel;
      continue;
    }
    if (!landed || parcel->lands_s >= landed->lands_s) landed = *parcel;
    parcel = parcels_.erase(parcel);
  }
  if (landed) last_landed_ = landed;
  // Water keeps arriving while parcels land step after step; a gap longer
  // than a few steps (the stream stretched by a raised nozzle, or the last
  // water of a closed valve down) ends the landing.
  water_.landing = last_landed_ && t_s - last_landed_->lands_s <= kLandingGapS;
  if (last_landed_) {
    water_.landing_m = last_landed_->landing_m;
    water_.flight_time_s = last_landed_->flight_s;
    water_.splash_radius_m = splash_radius_m(last_landed_->landing_m.norm());
  }

  rendered_jet_.present = false;
  if (leaving) {
    // The jet in the air, drawn along the trajectory leaving now: the points
    // whose water left the nozzle while it was flowing (a jet just opened
    // has not yet landed; a jet just closed still falls).
    rendered_jet_.trajectory_m.clear();
    for (std::size_t k = 0; k < trajectory_.size(); ++k) {
      const double age_s = static_cast<double>(k) * kTrajectorySampleS;
      if (age_s <= leaving->flight_time_s && flowing_at(t_s - age_s)) {
        rendered_jet_.trajectory_m.push_back(trajectory_[k]);
      }
    }
    rendered_jet_.present = rendered_jet_.trajectory_m.size() >= 2;
    rendered_jet_.outlet_diameter_m = kOutletDiameterM;
    rendered_jet_.breakup_fraction = kBreakupFraction;
    rendered_jet_.landing_m = water_.landing ? water_.landing_m
                              : rendered_jet_.present
                                  ? Eigen::Vector2d(rendered_jet_.trajectory_m.back().head<2>())
                                  : water_.landing_m;
    rendered_jet_.splash_radius_m = water_.landing ? water_.splash_radius_m : 0.0;
  }

  step_fires(t_s, dt_s);
}

void SimWorld::render_frame(std::uint64_t index) {
  const RenderedView view{&true_camera_, true_joints()};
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
