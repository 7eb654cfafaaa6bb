#pragma once
// One trial in its own process: draws its world, writes it as a scenario
// file, runs that file's incident through the real controller
// (harness::run_incident, as firetrack-sim does) and writes the report.
// The campaign reads the files; a worker that dies leaves what it had.

#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "firetrack/app/config/config.hpp"
#include "firetrack/campaign/distributions.hpp"

namespace firetrack::campaign {

// The files of a trial's folder.
inline constexpr const char* kScenarioFile = "scenario.toml";
inline constexpr const char* kDrawFile = "draw.json";
inline constexpr const char* kReportFile = "report.json";
inline constexpr const char* kLogFile = "worker.log";

// What a test makes a worker do instead of its incident, once its files
// are written: die of SIGABRT, or never finish.
enum class WorkerMisbehaviour { none, crash, hang };

struct WorkerSetup {
  std::size_t index = 0;
  std::uint64_t campaign_seed = 1;
  std::filesystem::path config_path;
  std::filesystem::path dir;  // the trial's folder, made already
  WorkerMisbehaviour misbehaviour = WorkerMisbehaviour::none;
};

// Throws what load_scenario, run_incident or a file write throws; the
// caller (the worker's main) turns it into an exit status.
void run_trial_worker(const WorkerSetup& setup, const Distributions& distributions,
                      const app::FiretrackConfig& config);

}  // namespace firetrack::campaign
