#include "firetrack/geometry/ballistics.hpp"

#include <cmath>

namespace firetrack::geometry {

namespace {

struct JetState {
  Eigen::Vector3d position_m;
  Eigen::Vector3d velocity_mps;
};

struct Derivative {
  Eigen::Vector3d velocity_mps;
  Eigen::Vector3d acceleration_mps2;
};

Derivative derivative(const JetState& state, const JetParameters& jet,
                      const Eigen::Vector3d& wind) {
  const Eigen::Vector3d relative = state.velocity_mps - wind;
  Eigen::Vector3d acceleration = -jet.drag_per_m * relative.norm() * relative;
  acceleration.z() -= jet.gravity_mps2;
  return {state.velocity_mps, acceleration};
}

JetState advance(const JetState& state, const Derivative& slope, double dt) {
  return {state.position_m + dt * slope.velocity_mps,
          state.velocity_mps + dt * slope.acceleration_mps2};
}

JetState rk4_step(const JetState& state, double dt, const JetParameters& jet,
                  const Eigen::Vector3d& wind) {
  const Derivative k1 = derivative(state, jet, wind);
  const Derivative k2 = derivative(advance(state, k1, 0.5 * dt), jet, wind);
  const Derivative k3 = derivative(advance(state, k2, 0.5 * dt), jet, wind);
  const Derivative k4 = derivative(advance(state, k3, dt), jet, wind);
  return {state.position_m + dt / 6.0 *
                                 (k1.velocity_mps + 2.0 * k2.velocity_mps + 2.0 * k3.velocity_mps +
                                  k4.velocity_mps),
          state.velocity_mps + dt / 6.0 *
                                   (k1.acceleration_mps2 + 2.0 * k2.acceleration_mps2 +
                                    2.0 * k3.acceleration_mps2 + k4.acceleration_mps2)};
}

// Cubic Hermite interpolation over one step, from positions and velocities
// at both ends: accurate to the integrator's own order, so the landing
// point does not suffer from the step's length.
Eigen::Vector3d hermite(const JetState& a, const JetState& b, double dt, double s) {
  const double s2 = s * s;
  const double s3 = s2 * s;
  const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
  const double h10 = s3 - 2.0 * s2 + s;
  const double h01 = -2.0 * s3 + 3.0 * s2;
  const double h11 = s3 - s2;
  return h00 * a.position_m + h10 * dt * a.velocity_mps + h01 * b.position_m +
         h11 * dt * b.velocity_mps;
}

// The step fraction where the path crosses z = 0, given z(0) > 0 >= z(1).
double ground_crossing_fraction(const JetState& a, const JetState& b, double dt) {
  double low = 0.0;
  double high = 1.0;
  for (int iteration = 0; iteration < 60; ++iteration) {
    const double middle = 0.5 * (low + high);
    if (hermite(a, b, dt, middle).z() > 0.0) {
      low = middle;
    } else {
      high = middle;
    }
  }
  return 0.5 * (low + high);
}

}  // namespace

double exit_speed_mps(const JetParameters& jet) {
  return jet.nozzle_velocity_coefficient *
         std::sqrt(2.0 * jet.pressure_mpa * 1e6 / jet.water_density_kg_per_m3);
}

std::string_view describe(BallisticsFailure failure) {
  switch (failure) {
    case BallisticsFailure::outlet_not_above_ground:
      return "the outlet is not above the ground";
    case BallisticsFailure::no_landing_within_max_flight:
      return "the jet does not reach the ground within the maximum flight time";
    case BallisticsFailure::invalid_parameters:
      return "the jet parameters are invalid (non-positive speed, step or flight time)";
  }
  return "unknown ballistics failure";
}

JetBallistics::JetBallistics(const RobotKinematics& kinematics, const JetParameters& jet)
    : kinematics_(kinematics), jet_(jet) {}

template <typename OnStep>
Expected<JetLanding, BallisticsFailure> JetBallistics::integrate(const JointAngles& command,
                                                                 OnStep&& on_step) const {
  const double speed_mps = exit_speed_mps(jet_);
  if (!(speed_mps > 0.0) || !(jet_.step_s > 0.0) || !(jet_.max_flight_s > 0.0) ||
      !(jet_.drag_per_m >= 0.0) || !jet_.wind_mps.allFinite()) {
    return unexpected(BallisticsFailure::invalid_parameters);
  }
  JetState state{kinematics_.outlet_position_m(command),
                 speed_mps * kinematics_.nozzle_direction(command)};
  if (!(state.position_m.z() > 0.0)) return unexpected(BallisticsFailure::outlet_not_above_ground);
  const Eigen::Vector3d wind{jet_.wind_mps.x(), jet_.wind_mps.y(), 0.0};

  double time_s = 0.0;
  on_step(time_s, state.position_m);
  while (time_s < jet_.max_flight_s) {
    const JetState next = rk4_step(state, jet_.step_s, jet_, wind);
    if (next.position_m.z() <= 0.0) {
      const double fraction = ground_crossing_fraction(state, next, jet_.step_s);
      const Eigen::Vector3d impact = hermite(state, next, jet_.step_s, fraction);
      JetLanding landing;
      landing.ground_m = {impact.x(), impact.y()};
      landing.flight_time_s = time_s + fraction * jet_.step_s;
      // Velocity at impact: linear between the step's ends is enough here.
      landing.impact_velocity_mps =
          (1.0 - fraction) * state.velocity_mps + fraction * next.velocity_mps;
      return landing;
    }
    state = next;
    time_s += jet_.step_s;
    on_step(time_s, state.position_m);
  }
  return unexpected(BallisticsFailure::no_landing_within_max_flight);
}

Expected<JetLanding, BallisticsFailure> JetBallistics::landing(const JointAngles& command) const {
  return integrate(command, [](double, const Eigen::Vector3d&) {});
}

Expected<JetLanding, BallisticsFailure> JetBallistics::trajectory(
    const JointAngles& command, double sample_period_s,
    std::vector<Eigen::Vector3d>& points) const {
  points.clear();
  if (!(sample_period_s > 0.0)) return unexpected(BallisticsFailure::invalid_parameters);
  double next_sample_s = 0.0;
  auto result = integrate(command, [&](double time_s, const Eigen::Vector3d& position) {
    if (time_s + 1e-12 >= next_sample_s) {
      points.push_back(position);
      next_sample_s += sample_period_s;
    }
  });
  if (result) {
    points.emplace_back(result->ground_m.x(), result->ground_m.y(), 0.0);
  }
  return result;
}

Expected<double, BallisticsFailure> JetBallistics::range_slope_m_per_deg(const JointAngles& command,
                                                                         double step_deg) const {
  const auto lower = landing({command.theta1_deg, command.theta2_deg - step_deg});
  if (!lower) return unexpected(lower.error());
  const auto upper = landing({command.theta1_deg, command.theta2_deg + step_deg});
  if (!upper) return unexpected(upper.error());
  return (upper->range_m() - lower->range_m()) / (2.0 * step_deg);
}

}  // namespace firetrack::geometry
