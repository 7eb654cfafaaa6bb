// The usual unit slips of a hand-edited configuration, found by what no
// installation would mean: every ground fire is seen 20 to 85 degrees from
// the downward vertical, so elevations below 1.6 are radians; no monitor
// stands 100 m high or has a 5 m link.

#include "firetrack/app/config/plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "firetrack/app/wiring/geometry_model.hpp"

namespace firetrack::app {
namespace {

constexpr double kLargestRadians = std::numbers::pi / 2.0 + 1e-9;
// Below this a value could be a small correction in degrees as well.
constexpr double kSmallestSuspectRadians = 0.25;
constexpr double kMetresPerFoot = 0.3048;
constexpr double kHighestMountM = 100.0;
constexpr double kLongestLinkM = 5.0;

std::string list_text(const std::vector<double>& values, double scale) {
  std::ostringstream out;
  out.precision(4);
  out << '[';
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? ", " : "") << values[i] * scale;
  out << ']';
  return out.str();
}

std::string number_text(double value) {
  std::ostringstream out;
  out.precision(4);
  out << value;
  return out.str();
}

// Every value within a quarter turn and at least one too large to be a
// fine correction in degrees: the list reads as radians.
bool looks_like_radians(const std::vector<double>& degrees) {
  if (degrees.empty()) return false;
  const bool all_small = std::all_of(degrees.begin(), degrees.end(), [](double value) {
    return std::abs(value) <= kLargestRadians;
  });
  const bool some_suspect = std::any_of(degrees.begin(), degrees.end(), [](double value) {
    return std::abs(value) >= kSmallestSuspectRadians;
  });
  return all_small && some_suspect;
}

void warn_radians(std::vector<config::KeyProblem>& warnings, const std::string& key,
                  const std::vector<double>& degrees, const char* why) {
  if (!looks_like_radians(degrees)) return;
  warnings.push_back({key, list_text(degrees, 1.0) + " deg looks like radians (" + why +
                               "); in degrees that would be " +
                               list_text(degrees, 180.0 / std::numbers::pi)});
}

// The farthest the configured jet model lands on flat ground within
// joint 2's limits, m; 0 where it lands nowhere.
double model_reach_m(const FiretrackConfig& config) {
  const GeometryModel model(config);
  double reach_m = 0.0;
  for (double theta2_deg = config.limits.joint2_min_deg; theta2_deg <= config.limits.joint2_max_deg;
       theta2_deg += 0.5) {
    if (const auto landing = model.jet.landing({0.0, theta2_deg})) {
      reach_m = std::max(reach_m, landing->range_m());
    }
  }
  return reach_m;
}

}  // namespace

std::vector<config::KeyProblem> plausibility_warnings(const FiretrackConfig& config) {
  std::vector<config::KeyProblem> warnings;
  warn_radians(warnings, "compensation.breakpoints_deg", config.compensation_breakpoints_deg,
               "a ground fire's line of sight lies 20 to 85 deg from the vertical");
  const auto& mount = config.robot.camera_mount;
  warn_radians(warnings, "camera.mount_rotation_deg",
               {mount.roll_deg, mount.pitch_deg, mount.yaw_deg},
               "a camera that looks below the nozzle is pitched by degrees, not by fractions");
  const auto& shots = config.control.test_shots;
  if (shots.enabled) {
    warn_radians(warnings, "control.test_shots.elevations_deg", shots.elevations_deg,
                 "shots land 20 to 85 deg from the vertical");
  }
  for (std::size_t i = 0; i < config.compensation_slopes.size(); ++i) {
    if (config.compensation_slopes[i] < 0.0) {
      warnings.push_back({"compensation.slopes",
                          "slope k" + std::to_string(i + 1) + " = " +
                              number_text(config.compensation_slopes[i]) +
                              " is negative: a falling jet needs more elevation with range, not "
                              "less (docs/commissioning-shots.md calls negative slopes suspect)"});
    }
  }
  if (config.robot.height_m > kHighestMountM) {
    warnings.push_back({"robot.height_m",
                        number_text(config.robot.height_m) + " m looks like centimetres or feet (" +
                            number_text(config.robot.height_m / 100.0) + " m or " +
                            number_text(config.robot.height_m * kMetresPerFoot) + " m)"});
  }
  if (config.robot.link_m > kLongestLinkM) {
    warnings.push_back({"robot.link_m", number_text(config.robot.link_m) +
                                            " m looks like centimetres (" +
                                            number_text(config.robot.link_m / 100.0) + " m)"});
  }
  const double radius_m = config.limits.monitoring_radius_m;
  if (radius_m > 0.0) {
    const double reach_m = model_reach_m(config);
    if (radius_m > reach_m) {
      warnings.push_back(
          {"robot.monitoring_radius_m",
           number_text(radius_m) + " m is beyond the configured jet's reach of " +
               number_text(reach_m) + " m at " + number_text(config.jet.pressure_mpa) +
               " MPa: fires out there get water that falls short (in feet it would be " +
               number_text(radius_m * kMetresPerFoot) + " m)"});
    }
  }
  return warnings;
}

}  // namespace firetrack::app
