#pragma once
// The water jet as a point mass under gravity and quadratic air drag,
// launched from the outlet along the nozzle axis, integrated numerically.
// The simulator draws and lands its jet with this; the controller uses it
// for planning (the slope of range against elevation) and the calibration
// tool for fitting.

#include <Eigen/Core>
#include <string_view>
#include <vector>

#include "firetrack/common/expected.hpp"
#include "firetrack/geometry/kinematics.hpp"

namespace firetrack::geometry {

inline constexpr double kStandardGravityMps2 = 9.80665;
inline constexpr double kWaterDensityKgPerM3 = 998.2;  // at 20 degrees C

struct JetParameters {
  double pressure_mpa = 0.8;                  // gauge pressure at the nozzle
  double nozzle_velocity_coefficient = 0.97;  // exit speed over Bernoulli's ideal
  // Quadratic drag: deceleration = drag_per_m * |v - wind| * (v - wind). An
  // effective figure for a jet breaking into drops; fitted, not derived.
  // The default is the configuration's ([jet] drag_per_m).
  double drag_per_m = 0.012;
  Eigen::Vector2d wind_mps = Eigen::Vector2d::Zero();
  double gravity_mps2 = kStandardGravityMps2;
  double water_density_kg_per_m3 = kWaterDensityKgPerM3;
  double step_s = 0.002;       // integration step (RK4)
  double max_flight_s = 20.0;  // a jet still airborne after this is an error
};

// Bernoulli: v = Cv * sqrt(2 p / rho).
double exit_speed_mps(const JetParameters& jet);

struct JetLanding {
  Eigen::Vector2d ground_m = Eigen::Vector2d::Zero();
  double flight_time_s = 0.0;
  Eigen::Vector3d impact_velocity_mps = Eigen::Vector3d::Zero();
  double range_m() const { return ground_m.norm(); }
};

enum class BallisticsFailure {
  outlet_not_above_ground,
  no_landing_within_max_flight,
  invalid_parameters,
};

std::string_view describe(BallisticsFailure failure);

class JetBallistics {
 public:
  JetBallistics(const RobotKinematics& kinematics, const JetParameters& jet);

  // Where the jet lands (z = 0) for a joint command.
  Expected<JetLanding, BallisticsFailure> landing(const JointAngles& command) const;

  // The jet's path from the outlet to the ground, one point per
  // sample_period_s and the landing point last. `points` is cleared and
  // refilled, so a caller that keeps it allocates only once.
  Expected<JetLanding, BallisticsFailure> trajectory(const JointAngles& command,
                                                     double sample_period_s,
                                                     std::vector<Eigen::Vector3d>& points) const;

  // d(range)/d(theta2) at a command, in metres per degree (central
  // difference over +-step_deg).
  Expected<double, BallisticsFailure> range_slope_m_per_deg(const JointAngles& command,
                                                            double step_deg = 0.02) const;

  const JetParameters& parameters() const { return jet_; }
  const RobotKinematics& kinematics() const { return kinematics_; }

 private:
  template <typename OnStep>
  Expected<JetLanding, BallisticsFailure> integrate(const JointAngles& command,
                                                    OnStep&& on_step) const;

  RobotKinematics kinematics_;
  JetParameters jet_;
};

}  // namespace firetrack::geometry
