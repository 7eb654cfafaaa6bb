#pragma once
// The real jet learned from where its water landed (docs/algorithms.md,
// "the jet fit"): the drag and the exit speed coefficient of the point-mass
// jet (JetBallistics) fitted by least squares to pairs (joint command,
// observed landing point), so that its flight times, its slope and its
// reach are the site's rather than the configuration's. And the jet's range
// as a function of joint 2, tabulated once per jet, for the elevation that
// reaches a range and the reach itself.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "firetrack/common/expected.hpp"
#include "firetrack/geometry/ballistics.hpp"
#include "firetrack/geometry/kinematics.hpp"

namespace firetrack::geometry {

// One observation: the water of `command` (joint angles) came down at
// `landing_m` on the ground.
struct JetShot {
  JointAngles command;
  Eigen::Vector2d landing_m = Eigen::Vector2d::Zero();
};

// The values a fit may take. The coefficient is the exit speed over
// Bernoulli's at the configured pressure, so it also takes up a supply
// that gives more or less than configured: it may exceed 1.
struct JetFitBounds {
  double drag_min_per_m = 0.002;
  double drag_max_per_m = 0.06;
  double velocity_coefficient_min = 0.6;
  double velocity_coefficient_max = 1.25;
};

struct JetFitOptions {
  // The pull toward the configured jet: a change of the drag's logarithm
  // by drag_log_spread, or of the coefficient by coefficient_spread of
  // itself, costs as much as prior_m of range residual. Weak beside real
  // residuals, it decides only what the shots cannot: shots at one
  // elevation fix one combination of drag and speed, not both, and then
  // the drag, the less certain of the two (a jet's effective drag varies
  // by several times with its break-up, a nozzle's coefficient by a few
  // per cent and the supply pressure by tens), takes most of the change.
  double prior_m = 0.3;
  double drag_log_spread = 0.6;
  double coefficient_spread = 0.1;
  // The integration step the fit flies its candidate jets with: coarser
  // than the controller's, the landing interpolated to the integrator's
  // order all the same (JetBallistics).
  double step_s = 0.02;
  int max_iterations = 40;
  // Where the search starts (a previous fit, when one more pair came):
  // empty, from the configured jet. The pull is toward the configured jet
  // either way.
  std::optional<double> start_drag_per_m;
  std::optional<double> start_velocity_coefficient;
};

struct JetFit {
  double drag_per_m = 0.0;
  double nozzle_velocity_coefficient = 0.0;
  // Per shot, observed range minus the fitted jet's, m.
  std::vector<double> residuals_m;
  double rms_residual_m = 0.0;
  int iterations = 0;
  bool drag_at_bound = false;
  bool velocity_coefficient_at_bound = false;
};

// Levenberg-Marquardt over (ln drag, coefficient) within the bounds, from
// the configured values: the residuals are the shots' ranges (the model jet
// has no wind, so its landing lies on the command's azimuth and only its
// range says anything about the jet), plus the weak pull toward
// `configured`. Refuses, naming the reason, with no shots, a shot that is
// not finite, bounds that do not hold the configured values or a jet that
// does not land.
Expected<JetFit, std::string> fit_jet(const RobotKinematics& kinematics,
                                      const JetParameters& configured,
                                      std::span<const JetShot> shots, const JetFitBounds& bounds,
                                      const JetFitOptions& options = {});

// `configured` with the fit's drag and coefficient.
JetParameters with_fit(const JetParameters& configured, double drag_per_m,
                       double nozzle_velocity_coefficient);

// A jet's ground range against joint 2 (joint angles) from joint2_min_deg
// to joint2_max_deg every step_deg: the model jet has no wind, so the range
// does not depend on joint 1. Built once per jet (some hundred landings,
// flown with a step of at least 20 ms), then asked without integrating;
// between samples linearly (at 0.5 degree a millimetre or two off).
class JetRangeTable {
 public:
  JetRangeTable(const JetBallistics& jet, double joint2_min_deg, double joint2_max_deg,
                double step_deg = 0.5);

  // The farthest the jet lands within joint 2's limits, and at what joint 2.
  double reach_m() const { return reach_m_; }
  double reach_theta2_deg() const { return reach_theta2_deg_; }
  // The joint 2 command that lands at `range_m` on the rising side (the
  // lower of the two elevations that reach it), interpolated; empty beyond
  // the reach or nearer than the nearest the jet lands.
  std::optional<double> theta2_for_range_deg(double range_m) const;
  // The range at a joint 2 command, interpolated; empty outside the table.
  std::optional<double> range_at_m(double theta2_deg) const;

 private:
  double min_deg_ = 0.0;
  double step_deg_ = 0.5;
  std::vector<double> ranges_m_;  // NaN where the jet did not land
  double reach_m_ = 0.0;
  double reach_theta2_deg_ = 0.0;
  std::size_t reach_index_ = 0;
};

}  // namespace firetrack::geometry
