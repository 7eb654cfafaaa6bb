#pragma once
// The geometry subcommands of firetrack-calibrate: each turns its inputs
// into one JSON object and an exit status.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

#include "firetrack/app/config/config.hpp"
#include "firetrack/app/wiring/geometry_model.hpp"

namespace firetrack::tools {

struct CommandResult {
  nlohmann::json output;
  int exit_status = 0;
};

// Exit status of `locate` when the pixel does not meet the ground.
inline constexpr int kExitNoGroundIntersection = 3;

CommandResult project_command(const app::GeometryModel& model, const geometry::JointAngles& joints,
                              const Eigen::Vector2d& ground_m);
CommandResult locate_command(const app::GeometryModel& model, const geometry::JointAngles& joints,
                             const Eigen::Vector2d& pixel_px);
CommandResult aim_command(const app::GeometryModel& model, const Eigen::Vector2d& target_m);

// For each fire, what the camera sees from a scan stop and what the robot
// does about it: the pixel, the ground point localised back from it, and
// the joint command. The scan stops with the camera at theta2 =
// scan_theta2_deg and theta1 = the fire's azimuth + stop_offset_deg (the
// scan overshoots a little before it stops).
struct LayoutOptions {
  std::vector<Eigen::Vector2d> fires_m;
  double scan_theta2_deg = 55.0;
  double stop_offset_deg = 3.0;
};
CommandResult layout_command(const app::GeometryModel& model, const LayoutOptions& options);

// The layout result as a table for a person.
std::string layout_table(const nlohmann::json& layout);

}  // namespace firetrack::tools
