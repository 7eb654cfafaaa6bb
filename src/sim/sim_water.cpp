// The water and the fires: where the jet lands (the world's own jet
// physics, src/sim/physics, with the true robot, the wind and the supply's
// pressure, delayed by the water's time of flight), what it puts on each
// fire, and the frames the camera sees.

#include <algorithm>
#include <cmath>

#include "firetrack/sim/sim_world.hpp"
#include "physics/nozzle_pose.hpp"
#include "physics/steam_plume.hpp"
#include "physics/water_physics.hpp"
#include "physics/wet_ground.hpp"

namespace firetrack::sim {
namespace {

constexpr double kTrajectorySampleS = 0.02;
// The share of the jet's path drawn as a stream (at least).
constexpr double kDenseSprayFraction = 0.7;
// Water arriving less often than this is no longer a landing jet, s.
constexpr double kLandingGapS = 0.1;

// The splash circle grows with range (the paper's §6): about 0.8 m at 20 m
// and 1.7 m at 65 m.
double splash_radius_m(double range_m) { return 0.4 + 0.02 * range_m; }

}  // namespace

ScenarioWater model_jet_water(double pressure_mpa, double velocity_coefficient, double drag_per_m) {
  // One class of large drops: their drag over mass is 3/4 C_D rho_air /
  // (rho_water D) with Newton's C_D while Re > 1000, which drag_scale sets
  // to drag_per_m.
  constexpr double kDiameterM = 0.01;
  constexpr double kNewtonDragCoefficient = 0.44;
  ScenarioWater water;
  water.pressure_mpa = pressure_mpa;
  water.nozzle_velocity_coefficient = velocity_coefficient;
  water.breakup_coefficient = 0.0;
  water.droplet_classes = 1;
  water.droplet_median_mm = kDiameterM * 1000.0;
  water.drag_scale = drag_per_m * physics::kWaterDensityKgPerM3 * kDiameterM /
                     (0.75 * kNewtonDragCoefficient * physics::kAirDensityKgPerM3);
  water.spray_air_coupling = 0.0;
  water.spray_cone_deg = 0.0;
  water.misalignment_deg = {0.0, 0.0};
  water.turbulence_m = 0.0;
  return water;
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
  // the joints, the pressure and the wind of that moment and lands one time
  // of flight later. The landing point now is where the latest parcel to
  // arrive came down, so an aim change reaches the ground a time of flight
  // later, and a jet just closed still falls.
  physics::WaterPhysics& physics = *water_physics_;
  physics.wind.advance_to(t_s);
  water_.wind_mps = physics.wind.now_mps();
  const bool flowing_now = flowing_at(t_s);
  // The flight leaving now: the next parcel, and the jet drawn in the air.
  // With the valve shut there is nothing to fly; the water still in the air
  // is drawn along the last flight's path.
  std::optional<physics::JetSolution> leaving;
  if (flowing_now) {
    const physics::NozzlePose pose = physics::nozzle_pose(true_robot_, true_joints());
    const physics::JetQuery query{pose.azimuth_rad, pose.elevation_rad, water_.pressure_mpa,
                                  water_.wind_mps};
    leaving = physics.jet.solve(query, &trajectory_);
    if (leaving) {
      last_flight_s_ = leaving->flight_time_s;
      last_core_fraction_ = leaving->core_length_fraction;
      parcels_.push_back({t_s + leaving->flight_time_s, leaving->centroid_m, leaving->flight_time_s,
                          leaving->along_unit, leaving->along_spread_m, leaving->across_spread_m,
                          water_.flow_fraction, physics.supply.established()});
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
    const WaterParcel& parcel = *last_landed_;
    // Turbulence moves the footprint about where the flight puts it.
    const double range_m = parcel.landing_m.norm();
    const Eigen::Vector2d wander = physics.wander.offset_m(t_s, range_m);
    const Eigen::Vector2d across_unit(-parcel.along_unit.y(), parcel.along_unit.x());
    water_.landing_m = parcel.landing_m + wander.x() * parcel.along_unit + wander.y() * across_unit;
    water_.footprint_centroid_m = parcel.landing_m;
    water_.flight_time_s = parcel.flight_s;
    water_.landing_flow_fraction = parcel.flow_fraction;
    water_.landing_flow_lpm = parcel.flow_fraction * physics.rated_flow_lpm;
    water_.landing_established = parcel.established;
    water_.footprint_along_unit = parcel.along_unit;
    water_.footprint_along_m = parcel.along_spread_m;
    water_.footprint_across_m = parcel.across_spread_m;
    water_.splash_radius_m = splash_radius_m(range_m);
  }

  rendered_jet_.present = false;
  if (flowing_now || !parcels_.empty()) {
    // The jet in the air, drawn along the trajectory leaving now (or the
    // last one): the points whose water left the nozzle while it was
    // flowing (a jet just opened has not yet landed; a jet just closed
    // still falls).
    rendered_jet_.trajectory_m.clear();
    for (std::size_t k = 0; k < trajectory_.size(); ++k) {
      const double age_s = static_cast<double>(k) * kTrajectorySampleS;
      if (age_s <= last_flight_s_ && flowing_at(t_s - age_s)) {
        rendered_jet_.trajectory_m.push_back(trajectory_[k]);
      }
    }
    rendered_jet_.present = rendered_jet_.trajectory_m.size() >= 2;
    rendered_jet_.outlet_diameter_m = scenario_.water.nozzle_diameter_mm / 1000.0;
    // Drawn whole (core and dense spray) until the spray thins: a fire jet
    // looks a white stream to the eye and the camera long after its core
    // has broken, and frays into visible drops over the last of its path.
    rendered_jet_.breakup_fraction = std::max(last_core_fraction_, kDenseSprayFraction);
    rendered_jet_.landing_m = water_.landing ? water_.landing_m
                              : rendered_jet_.present
                                  ? Eigen::Vector2d(rendered_jet_.trajectory_m.back().head<2>())
                                  : water_.landing_m;
    rendered_jet_.splash_radius_m = water_.landing ? water_.splash_radius_m : 0.0;
    rendered_jet_.footprint_along_unit = water_.footprint_along_unit;
    rendered_jet_.footprint_along_m = water_.footprint_along_m;
    rendered_jet_.footprint_across_m = water_.footprint_across_m;
    rendered_jet_.wind_mps = water_.wind_mps;
  }

  step_fires(t_s, dt_s);
}

void SimWorld::render_frame(std::uint64_t index) {
  RenderedView view{&true_camera_, true_joints()};
  const JointSpeeds speeds = true_joint_speeds();
  view.theta1_speed_dps = speeds.theta1_dps;
  view.theta2_speed_dps = speeds.theta2_dps;
  view.illuminator_on = illuminator_.high == wiring_.illuminator_active_high;
  const hal::FilterStatus filter = filter_.status();
  if (filter.position != hal::FilterPosition::ir_in) {
    // What the water has left, as of this frame (the visible light's).
    if (renderer_.settings().wet_ground) rendered_jet_.wet_ground = wet_ground_->rendered(now_s_);
    rendered_jet_.steam = steam_->puffs();
  }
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
