// firetrack-calibrate: a command-line window onto the geometry (project,
// locate, aim, layout), later extended with the commissioning procedures.
// Each subcommand prints one JSON object on stdout.
//
// Exit status: 0 done, 2 bad arguments or configuration, 3 the pixel given
// to `locate` does not meet the ground.

#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "common/cli_values.hpp"
#include "firetrack/app/config/config.hpp"
#include "firetrack/app/wiring/geometry_model.hpp"
#include "firetrack/config/config_error.hpp"
#include "geometry_commands.hpp"
#include "subcommand_registry.hpp"

namespace {

using firetrack::tools::parse_pair;

constexpr int kExitUsage = 2;

// Parses an "A,B" option value or reports the option by name.
Eigen::Vector2d pair_or_throw(const std::string& text, const std::string& option) {
  const auto value = parse_pair(text);
  if (!value) {
    throw CLI::ValidationError(option,
                               "expected two numbers separated by a comma, got '" + text + "'");
  }
  return {(*value)[0], (*value)[1]};
}

int usage_error(const CLI::App& app, const CLI::Error& error) {
  std::cerr << "firetrack-calibrate: " << error.what() << "\n\n" << app.help();
  return kExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "firetrack-calibrate: the geometry of a firetrack installation, one JSON object per call"};
  app.require_subcommand(1);

  std::string config_path;
  double theta1_deg = 0.0;
  double theta2_deg = 0.0;
  std::string ground_text;
  std::string pixel_text;
  std::string target_text;
  std::vector<std::string> fire_texts;
  double scan_theta2_deg = 55.0;
  double stop_offset_deg = 3.0;
  bool table = false;

  auto add_config = [&](CLI::App* command) {
    command->add_option("--config", config_path, "firetrack TOML configuration")->required();
  };
  auto add_joints = [&](CLI::App* command) {
    command->add_option("--theta1", theta1_deg, "joint 1 angle at capture, degrees")->required();
    command->add_option("--theta2", theta2_deg, "joint 2 angle at capture, degrees")->required();
  };

  CLI::App* project = app.add_subcommand(
      "project", "ground point -> pixel: {\"pixel\": [u, v], \"visible\": bool}");
  add_config(project);
  add_joints(project);
  project->add_option("--ground", ground_text, "ground point X,Y in metres")->required();

  CLI::App* locate =
      app.add_subcommand("locate", "pixel -> ground point (eq 1 to 7): {\"ground_m\": [x, y]}");
  add_config(locate);
  add_joints(locate);
  locate->add_option("--pixel", pixel_text, "pixel U,V")->required();

  CLI::App* aim = app.add_subcommand("aim", "ground target -> joint command (eq 8 and 9)");
  add_config(aim);
  aim->add_option("--target", target_text, "ground target X,Y in metres")->required();

  CLI::App* layout = app.add_subcommand(
      "layout",
      "for each fire: the pixel it is seen at from a scan stop, the ground point located "
      "back from it, and the joint command");
  add_config(layout);
  layout->add_option("--fire", fire_texts, "fire X,Y in metres (repeatable)")->required();
  layout->add_option("--scan-theta2", scan_theta2_deg, "camera elevation during the scan, degrees");
  layout->add_option("--stop-offset", stop_offset_deg,
                     "how far past the fire's azimuth the scan stops, degrees");
  layout->add_flag("--table", table, "print a table for a person instead of JSON");

  std::vector<std::pair<CLI::App*, firetrack::tools::Subcommand*>> commissioning;
  for (const auto& command : firetrack::tools::registered_subcommands()) {
    commissioning.emplace_back(command->add(app), command.get());
  }

  Eigen::Vector2d point_input = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> fires;
  try {
    app.parse(argc, argv);
    if (project->parsed()) point_input = pair_or_throw(ground_text, "--ground");
    if (locate->parsed()) point_input = pair_or_throw(pixel_text, "--pixel");
    if (aim->parsed()) point_input = pair_or_throw(target_text, "--target");
    for (const std::string& text : fire_texts) fires.push_back(pair_or_throw(text, "--fire"));
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::ParseError& error) {
    const CLI::App* failed = app.get_subcommands().empty() ? &app : app.get_subcommands().front();
    return usage_error(*failed, error);
  }

  for (const auto& [parsed, command] : commissioning) {
    if (parsed->parsed()) return command->run();
  }

  std::optional<firetrack::app::GeometryModel> model;
  try {
    model.emplace(firetrack::app::load_config(config_path));
  } catch (const firetrack::config::ConfigError& error) {
    std::cerr << error.what() << '\n';
    return kExitUsage;
  }

  const firetrack::geometry::JointAngles joints{theta1_deg, theta2_deg};
  firetrack::tools::CommandResult result;
  if (project->parsed()) {
    result = firetrack::tools::project_command(*model, joints, point_input);
  } else if (locate->parsed()) {
    result = firetrack::tools::locate_command(*model, joints, point_input);
  } else if (aim->parsed()) {
    result = firetrack::tools::aim_command(*model, point_input);
  } else {
    firetrack::tools::LayoutOptions options{fires, scan_theta2_deg, stop_offset_deg};
    result = firetrack::tools::layout_command(*model, options);
    if (table) {
      std::cout << firetrack::tools::layout_table(result.output);
      return result.exit_status;
    }
  }
  std::cout << result.output.dump() << '\n';
  return result.exit_status;
}
