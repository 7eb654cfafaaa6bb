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
#include "firetrack/geometry/aim_correction.hpp"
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

  // launch_aim (TrackConfig::loop): a landing point, the joints its water
  // left the nozzle at, and the jet's d(range)/d(theta2) there. Kept for
  // launch_window_s, whatever the aim did since; points captured before
  // start()'s settled_after are ignored (the valve's and the pump's
  // run-up).
  void add_launched_landing(const Eigen::Vector2d& landing_m, hal::Timestamp captured,
                            hal::Timestamp launched, const geometry::JointAngles& launched_at,
                            double range_slope_m_per_deg);
  // launch_aim: where the water of `command` lands, as the last
  // launch_window_s of landing points say: each moved from the aim it left
  // at to `command` (joint 1 turns it about the robot's axis, joint 2
  // moves it along the range by the slope), their median once there are
  // landing_samples of them and three quarters agree. Points whose aim
  // lies more than kMaxReferencedDeg from `command` are left out: the slope
  // holds only near its aim.
  std::optional<Eigen::Vector2d> launched_landing(const geometry::JointAngles& command) const;
  // The landing the loop goes by: launched_landing(command) with
  // launch_aim, settled_landing() otherwise.
  std::optional<Eigen::Vector2d> current_landing(const geometry::JointAngles& command) const;
  static constexpr double kMaxReferencedDeg = 2.0;
  static constexpr double kLaunchDriftWindowS = 6.0;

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
  // The points' median, once there are landing_samples of them and three
  // quarters lie within max_landing_spread_m of it.
  std::optional<Eigen::Vector2d> agreed_median(const std::vector<Eigen::Vector2d>& points) const;
  std::optional<AimStep> launch_correction(const Eigen::Vector2d& fire_m,
                                           double range_slope_m_per_deg);
  // Bounded and applied to command_: the step toward `full` at `gain`.
  AimStep step_toward(const geometry::AimCorrection& full, double gain,
                      const Eigen::Vector2d& error_m);
  // launch_aim: the drift of where `command`'s water lands, by launch
  // time, from the last kLaunchDriftWindowS of points; zero unless clear of
  // their scatter.
  Eigen::Vector2d launch_drift_mps(const geometry::JointAngles& command) const;
  struct LaunchedLanding;
  // A point moved from its launch aim to `command`; none where the two lie
  // more than kMaxReferencedDeg apart.
  static std::optional<Eigen::Vector2d> referenced(const LaunchedLanding& point,
                                                   const geometry::JointAngles& command);
  struct LaunchedLanding {
    hal::Timestamp captured;
    hal::Timestamp launched;
    Eigen::Vector2d landing_m;
    geometry::JointAngles launched_at;
    double range_slope_m_per_deg = 0.0;
  };
  std::vector<LaunchedLanding> launched_;
  std::optional<hal::Timestamp> last_launch_correction_;
  hal::Timestamp launch_valid_after_;  // start()'s settled_after
  std::vector<TimedOffset> offsets_;
  geometry::JointAngles offsets_command_;
  Eigen::Vector2d drift_mps_ = Eigen::Vector2d::Zero();
};

}  // namespace firetrack::control
