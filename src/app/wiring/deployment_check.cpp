#include "firetrack/app/wiring/deployment_check.hpp"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "firetrack/config/config_error.hpp"
#include "firetrack/sim/scenario.hpp"

namespace firetrack::app {
namespace {

namespace fs = std::filesystem;

// Appended piece by piece: GCC 12 at -O3 warns falsely (-Wrestrict) on
// "\"" + text + "\"".
std::string quoted(const fs::path& path) {
  std::string text(1, '"');
  text += path.string();
  text += '"';
  return text;
}

// The folder exists and this user may create files in it, or the nearest
// folder above it that exists allows making it.
void check_writable_folder(std::vector<config::KeyProblem>& problems, const std::string& key,
                           const fs::path& folder) {
  const fs::path absolute = fs::absolute(folder).lexically_normal();
  std::error_code error;
  if (fs::exists(absolute, error)) {
    if (!fs::is_directory(absolute, error)) {
      problems.push_back({key, quoted(absolute) + " is not a folder"});
    } else if (::access(absolute.c_str(), W_OK | X_OK) != 0) {
      problems.push_back({key, quoted(absolute) + " cannot be written by this user"});
    }
    return;
  }
  fs::path existing = absolute.parent_path();
  while (!existing.empty() && !fs::exists(existing, error)) {
    if (existing == existing.root_path()) break;
    existing = existing.parent_path();
  }
  if (!fs::is_directory(existing, error)) {
    problems.push_back({key, quoted(absolute) + " cannot be made: " + quoted(existing) +
                                 " above it is not a folder"});
  } else if (::access(existing.c_str(), W_OK | X_OK) != 0) {
    problems.push_back({key, quoted(absolute) + " does not exist and cannot be made: " +
                                 quoted(existing) + " cannot be written by this user"});
  }
}

void check_scenario(std::vector<config::KeyProblem>& problems, const DevicesConfig& devices) {
  if (!devices.all_simulated()) return;
  const std::string key = "devices.sim.scenario";
  if (!devices.sim.scenario) {
    problems.push_back({key, "every device class is simulated, so the world needs a scenario"});
    return;
  }
  const fs::path path = fs::absolute(*devices.sim.scenario).lexically_normal();
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    problems.push_back(
        {key, quoted(path) + (fs::exists(path, error) ? " is not a file" : " does not exist")});
    return;
  }
  try {
    sim::load_scenario(path);
  } catch (const config::ConfigError& scenario_error) {
    problems.push_back({key, quoted(path) + " does not load:\n" + scenario_error.what()});
  }
}

bool addresses_overlap(const std::string& a, const std::string& b) {
  const auto any = [](const std::string& address) {
    return address == "0.0.0.0" || address == "::" || address.empty();
  };
  return a == b || any(a) || any(b);
}

}  // namespace

std::vector<config::KeyProblem> deployment_problems(const FiretrackConfig& config) {
  std::vector<config::KeyProblem> problems;
  if (config.devices) check_scenario(problems, *config.devices);
  check_writable_folder(problems, "records.directory", config.records.directory);
  check_writable_folder(problems, "daemon.test_shots_directory",
                        config.daemon.test_shots_directory);
  const fs::path aim_map = config.daemon.aim_map_file;
  check_writable_folder(problems, "daemon.aim_map_file",
                        aim_map.has_parent_path() ? aim_map.parent_path() : fs::path("."));
  std::error_code error;
  if (fs::exists(aim_map, error) && !fs::is_regular_file(aim_map, error)) {
    problems.push_back({"daemon.aim_map_file", quoted(fs::absolute(aim_map)) + " is not a file"});
  }
  const auto& bms = config.bms;
  const auto& view = config.liveview;
  if (bms.enabled && view.enabled && bms.port != 0 && bms.port == view.port &&
      addresses_overlap(bms.address, view.address)) {
    problems.push_back({"liveview.port", std::to_string(view.port) + " on " + view.address +
                                             " is [bms] port " + std::to_string(bms.port) + " on " +
                                             bms.address +
                                             " too: the second server could not listen"});
  }
  return problems;
}

}  // namespace firetrack::app
