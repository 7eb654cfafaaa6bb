#include "firetrack/campaign/trial_worker.hpp"

#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "firetrack/campaign/trial_draw.hpp"
#include "firetrack/harness/sim_incident.hpp"
#include "firetrack/sim/scenario.hpp"

namespace firetrack::campaign {
namespace {

// Written to a temporary name and renamed, so that a file either is whole
// or is not there: a worker killed while writing leaves no half report.
void write_file(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path partial = path.string() + ".partial";
  {
    std::ofstream file(partial);
    file << text;
    file.close();
    if (!file) throw std::runtime_error("cannot write " + partial.string());
  }
  std::filesystem::rename(partial, path);
}

std::string scenario_header(const WorkerSetup& setup, const TrialDraw& draw) {
  return "# firetrack-campaign trial " + std::to_string(setup.index) + " of campaign seed " +
         std::to_string(setup.campaign_seed) + " (trial seed " + std::to_string(draw.seed) +
         "), drawn against " + setup.config_path.string() +
         ".\n# Re-run it alone: firetrack-sim --scenario <this file> --config " +
         setup.config_path.string() + " --json\n";
}

}  // namespace

void run_trial_worker(const WorkerSetup& setup, const Distributions& distributions,
                      const app::FiretrackConfig& config) {
  const TrialDraw draw = draw_trial(distributions, config, setup.campaign_seed, setup.index);
  const std::filesystem::path scenario_path = setup.dir / kScenarioFile;
  write_file(scenario_path, scenario_header(setup, draw) + sim::scenario_toml(draw.scenario));
  write_file(setup.dir / kDrawFile, to_json(draw).dump(2) + "\n");
  if (setup.misbehaviour == WorkerMisbehaviour::crash) std::abort();
  if (setup.misbehaviour == WorkerMisbehaviour::hang) {
    for (;;) ::pause();
  }
  // The file, not the draw in memory: what runs is what re-runs.
  const sim::Scenario scenario = sim::load_scenario(scenario_path);
  harness::IncidentOptions options;
  options.progress = [](const std::string& line) { std::cerr << line << "\n"; };
  const harness::IncidentReport report = harness::run_incident(config, scenario, options);
  write_file(setup.dir / kReportFile, harness::to_json(report).dump(2) + "\n");
}

}  // namespace firetrack::campaign
