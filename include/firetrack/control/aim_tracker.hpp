#pragma once
// The closed loop's correction step (paper §4, "dynamically adjusts the
// water landing point"): from settled landing points and the fire's
// position, a bounded correction of the aim. The water's time of flight
// delays every observation, so a correction is made only once the landing
// point has settled after the previous aim change, with a gain below 1.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "firetrack/control/control_config.hpp"
#include "firetrack/geometry/kinematics.hpp"
#include "firetrack/hal/clock.hpp"

namespace firetrack::control {

struct AimStep {
  geometry::JointAngles command;                        // the new joint command
  Eigen::Vector2d error_m = Eigen::Vector2d::Zero();    // fire minus landing, before the step
  Eigen::Vector2d drift_mps = Eigen::Vector2d::Zero();  // the water's drift, as estimated
};

// What the jet model expects, for following a drift: where the current
// command should land the water, and how long after `now` the water of the
// next command will be measured (the move, the time of flight, settling).
struct DriftReference {
  Eigen::Vector2d predicted_landing_m = Eigen::Vector2d::Zero();
  hal::Timestamp now;
  double lead_s = 0.0;
};

class AimTracker {
 public:
  explicit AimTracker(const TrackConfig& config);

  // A new open-loop aim: corrections start again from it.
  void start(const geometry::JointAngles& open_loop_command, hal::Timestamp settled_after);
  // The aim changed at `now`; the landing point settles `settle_s` later.
  void aim_changed(hal::Timestamp now, double settle_s);
  // A correction made from the learned jet rather than by a step of this
  // loop: `command` is the new aim, and the total correction is bounded
  // from it from now on. Counts as a correction.
  void rebase(const geometry::JointAngles& command);
  // The drift's offsets were taken against another jet's predictions:
  // forgotten, or moved by `by` where the prediction at the same aim moved
  // by -by.
  void forget_drift();
  // The aim moved by `delta` on purpose (the spray pattern's next point):
  // the command and the total correction's bound move with it; not a
  // correction.
  void move_by(const geometry::JointAngles& delta);
  void shift_drift_offsets(const Eigen::Vector2d& by);

  // One landing point, localised on the ground, from a frame captured at
  // `captured`. Points from before the settle time are ignored.
  void add_landing(const Eigen::Vector2d& landing_m, hal::Timestamp captured);

  // The median of the settled landing points, once there are enough and
  // they agree; empty otherwise.
  std::optional<Eigen::Vector2d> settled_landing() const;

  // A correction toward the fire, or nothing while unsettled or within the
  // deadband. range_slope_m_per_deg: d(range)/d(theta2) at the aim.
  // With `drift`, the offset between where the water lands and where the
  // model says it should is compared with the previous correction's: a
  // steady change (the pressure falling, the wind rising) is extrapolated
  // over the lead time, so that a drifting jet is followed without a lag.
  std::optional<AimStep> correction(const Eigen::Vector2d& fire_m, double range_slope_m_per_deg,
                                    const std::optional<DriftReference>& drift = std::nullopt);

  const geometry::JointAngles& command() const { return command_; }
  const geometry::JointAngles& open_loop_command() const { return open_loop_; }
  hal::Timestamp settled_after() const { return settled_after_; }
  int corrections() const { return corrections_; }

 private:
  TrackConfig config_;
  geometry::JointAngles open_loop_;
  geometry::JointAngles command_;
  hal::Timestamp settled_after_;
  std::vector<Eigen::Vector2d> landings_m_;
  std::vector<hal::Timestamp> landing_times_;
  int corrections_ = 0;
  // Where the water landed against where the model put it, window by
  // window at nearly the same aim, and the drift fitted to them.
  struct TimedOffset {
    hal::Timestamp at;
    Eigen::Vector2d offset_m;
  };
  Eigen::Vector2d drift_rate() const;
  std::vector<TimedOffset> offsets_;
  geometry::JointAngles offsets_command_;
  Eigen::Vector2d drift_mps_ = Eigen::Vector2d::Zero();
};

}  // namespace firetrack::control
