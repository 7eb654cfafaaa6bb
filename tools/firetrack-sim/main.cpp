// firetrack-sim: runs one simulated incident, the controller against a
// simulated robot, camera, water jet and fire, and reports how it went.
//
// Exit status: 0 the incident ran (whatever its outcome), 2 bad arguments,
// configuration or scenario, 1 an unexpected error.

#include <CLI/CLI.hpp>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "default_config.hpp"
#include "firetrack/app/config/config.hpp"
#include "firetrack/config/config_error.hpp"
#include "firetrack/harness/sim_incident.hpp"
#include "firetrack/sim/scenario.hpp"

namespace {

constexpr int kExitUsage = 2;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"firetrack-sim: one simulated incident through the real control code"};
  std::string scenario_path;
  std::string config_path = default_sim_config();
  bool json = false;
  std::string record_dir;
  bool realtime = false;
  app.add_option("--scenario", scenario_path, "scenario TOML: the world as it really is")
      ->required();
  app.add_option("--config", config_path, "controller configuration: what it believes")
      ->capture_default_str();
  app.add_flag("--json", json, "print the report as one JSON object on stdout");
  app.add_option("--record", record_dir, "write pictures of the incident to this folder");
  app.add_flag("--realtime", realtime, "run at the speed of the wall clock");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);
    std::cerr << "firetrack-sim: " << error.what() << "\n\n" << app.help();
    return kExitUsage;
  }

  if (!record_dir.empty()) {
    // A folder that cannot be written is a bad argument, found before the run.
    std::error_code error;
    std::filesystem::create_directories(record_dir, error);
    if (error || !std::filesystem::is_directory(record_dir)) {
      std::cerr << "firetrack-sim: --record: cannot create the folder " << record_dir
                << (error ? ": " + error.message() : "") << "\n";
      return kExitUsage;
    }
  }

  try {
    const firetrack::app::FiretrackConfig config = firetrack::app::load_config(config_path);
    const firetrack::sim::Scenario scenario = firetrack::sim::load_scenario(scenario_path);
    firetrack::harness::IncidentOptions options;
    options.realtime = realtime;
    options.progress = [](const std::string& line) { std::cerr << line << "\n"; };
    if (!record_dir.empty()) options.record_dir = record_dir;
    const firetrack::harness::IncidentReport report =
        firetrack::harness::run_incident(config, scenario, options);
    if (!record_dir.empty()) {
      const std::filesystem::path report_path = std::filesystem::path(record_dir) / "report.json";
      std::ofstream report_file(report_path);
      report_file << firetrack::harness::to_json(report).dump(2) << "\n";
      if (!report_file) {
        std::cerr << "firetrack-sim: --record: cannot write " << report_path.string() << "\n";
        return 1;
      }
      std::cerr << "pictures of the incident:\n";
      for (const std::filesystem::path& picture : report.recorded) {
        std::cerr << "  " << picture.string() << "\n";
      }
      std::cerr << "  " << report_path.string() << " (the report)\n";
    }
    if (json) {
      std::cout << firetrack::harness::to_json(report).dump(2) << "\n";
    } else {
      std::cout << "outcome: " << report.outcome << "\n";
    }
    return 0;
  } catch (const firetrack::config::ConfigError& error) {
    std::cerr << "firetrack-sim: " << error.what() << "\n";
    return kExitUsage;
  } catch (const std::invalid_argument& error) {
    std::cerr << "firetrack-sim: " << error.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& error) {
    std::cerr << "firetrack-sim: unexpected error: " << error.what() << "\n";
    return 1;
  }
}
