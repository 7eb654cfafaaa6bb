#pragma once
// Commissioning: the elevation compensation (paper eq 9) fitted to test
// shots. Each shot commands the joints and records where the water landed;
// the line of sight to that landing point (eq 8, from the pivot height)
// against the commanded elevation is one sample of the compensation. The
// least-squares fit itself is geometry::fit_compensation_slopes (and
// geometry::fit_compensation_breakpoints where breakpoints are freed); this
// layer reads the shots file, checks the shots against the configuration,
// names what is wrong, and reports residuals, the config fragment and a plot.

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "firetrack/app/calibration/shots_coverage.hpp"
#include "firetrack/app/config/config.hpp"
#include "firetrack/common/expected.hpp"

namespace firetrack::app::calibration {

struct TestShot {
  int line = 0;             // of its [[shot]] table in the shots file, for messages
  double theta1_deg = 0.0;  // joint angles commanded (the joints' own, before zero offsets)
  double theta2_deg = 0.0;
  // Where the water landed on the ground, or only how far out it did.
  std::optional<Eigen::Vector2d> landing_m;
  double range_m = 0.0;  // from the pivot's foot; hypot(x, y) where landing_m is given
};

// Reads `[[shot]]` tables: theta1_deg, theta2_deg and either x_m and y_m or
// range_m. The error lists every problem as "file:line: key: message".
Expected<std::vector<TestShot>, std::string> parse_shots(std::string_view toml_text,
                                                         const std::string& source_name);
Expected<std::vector<TestShot>, std::string> load_shots(const std::filesystem::path& path);

struct ShotsFitOptions {
  // Empty: the configuration's compensation.breakpoints_deg.
  std::vector<double> breakpoints_deg;
  // 0-based indices of the breakpoints to fit with the slopes, starting
  // from the values above; empty: the breakpoints stay as given.
  std::vector<std::size_t> free_breakpoints{};
  // A landing farther than this from the commanded azimuth (joint 1 with
  // its zero offset) is not this shot's water, or the joint 1 zero is wrong.
  double max_bearing_error_deg = 30.0;
  // Closer than this to the robot the bearing means nothing and is not checked.
  double min_range_for_bearing_m = 1.0;
  // A fit whose highest shot falls short of the monitoring radius's line of
  // sight by more than [control.test_shots] max_extrapolation_deg is refused
  // unless this is set (it then stands, with a warning).
  bool allow_extrapolation = false;
};

struct ShotResidual {
  int line = 0;
  double command_theta2_deg = 0.0;         // geometric (zero offset applied)
  double line_of_sight_deg = 0.0;          // eq 8 to the observed landing point
  double observed_compensation_deg = 0.0;  // command minus line of sight
  double fitted_compensation_deg = 0.0;    // the fitted eq 9 at that line of sight
  double residual_deg = 0.0;               // fitted minus observed
  // How far from this landing point the fitted aim would put the water
  // (positive: beyond it), to first order: residual / (1 + local slope)
  // times d(range)/d(line of sight) = H / cos^2.
  double residual_m = 0.0;
};

// The real jet fitted to the same shots (geometry::fit_jet, within
// [control.jet_learning]'s bounds): its drag and velocity coefficient,
// what it reaches, and the [jet] fragment for the configuration.
struct JetFitResult {
  double drag_per_m = 0.0;
  double nozzle_velocity_coefficient = 0.0;  // over Bernoulli's at the configured pressure
  bool drag_at_bound = false;
  bool velocity_coefficient_at_bound = false;
  std::vector<double> residuals_m;  // per shot, observed range minus the fitted jet's
  double rms_residual_m = 0.0;
  double reach_m = 0.0;  // within joint 2's limits
  // "[jet]\npressure_mpa = ...\nnozzle_velocity_coefficient = ...\ndrag_per_m = ...\n"; where
  // the fitted coefficient exceeds 1 (the supply gives more than configured) the coefficient is
  // 1 and the pressure raised to the same exit speed, since [jet] takes none above 1.
  std::string config_fragment;
};

struct ShotsFitResult {
  std::vector<double> breakpoints_deg;  // as fitted where free_breakpoints asked
  std::vector<double> start_breakpoints_deg;
  // Where breakpoints were fitted: the slopes' RMS at the starting ones.
  std::optional<double> start_rms_residual_deg;
  std::vector<double> slopes;
  std::vector<ShotResidual> shots;
  double rms_residual_deg = 0.0;
  double rms_residual_m = 0.0;
  double max_abs_residual_m = 0.0;
  // "[compensation]\nbreakpoints_deg = [...]\nslopes = [...]\n", as
  // config.cpp reads it.
  std::string config_fragment;
  // The jet, where it could be fitted; else why not (the compensation fit
  // stands either way).
  std::optional<JetFitResult> jet;
  std::string jet_refusal;
  // Per segment (at the fitted breakpoints) and against the monitoring radius.
  ShotsCoverage coverage;
  // What a person should know although the fit stands (the extrapolation
  // let through by allow_extrapolation).
  std::vector<std::string> warnings;
};

// Refuses, naming the shot (numbered from 1, and its file line) or the
// segment: fewer shots than slopes, a segment with fewer than two shots'
// lines of sight in it, a command outside joint 2's limits, a landing
// behind or beside the commanded azimuth, a highest shot short of the
// monitoring radius by more than the configured margin (unless allowed),
// a negative slope or one outside what the configuration accepts.
Expected<ShotsFitResult, std::string> fit_shots(const std::vector<TestShot>& shots,
                                                const FiretrackConfig& config,
                                                const ShotsFitOptions& options = {});

// The TOML lines of the [jet] section for a fitted jet (see JetFitResult).
std::string jet_fragment(const geometry::JetParameters& configured, double drag_per_m,
                         double nozzle_velocity_coefficient);

// The TOML lines of the [compensation] section for these values.
std::string compensation_fragment(const std::vector<double>& breakpoints_deg,
                                  const std::vector<double>& slopes);

// A PNG of the observed compensation per shot (dots) and the fitted curve
// (line, dashed where no shot covers it: below the lowest shot's line of
// sight and above the highest) against the line-of-sight theta2, out to the
// monitoring radius's, with axes, ticks and labels.
Expected<bool, std::string> write_fit_plot(const ShotsFitResult& fit,
                                           const std::filesystem::path& png_path, int width_px,
                                           int height_px);

}  // namespace firetrack::app::calibration
