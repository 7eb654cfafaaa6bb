#pragma once
// A campaign: every trial in its own worker process (this program again,
// in its worker mode), a few at a time, each bounded in wall time; then
// the figures over all of them, and with an output folder each trial's
// files and the campaign's pictures.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "firetrack/campaign/campaign_progress.hpp"
#include "firetrack/campaign/campaign_summary.hpp"
#include "firetrack/campaign/distributions.hpp"
#include "firetrack/campaign/trial_result.hpp"

namespace firetrack::campaign {

struct CampaignSetup {
  std::vector<std::size_t> trial_indices;  // 0 .. N-1, or the one trial re-run alone
  std::size_t trials = 0;                  // N: the campaign's size, for the folders' names
  std::uint64_t seed = 1;
  std::filesystem::path config_path;                        // absolute
  std::optional<std::filesystem::path> distributions_path;  // absolute; none: the defaults
  int jobs = 1;
  double trial_timeout_s = 600.0;
  std::optional<std::filesystem::path> out_dir;
  // This program, run as each trial's worker; `worker_arguments` are what
  // it needs besides the trial (--config, --distributions, the hooks).
  std::filesystem::path worker_executable;
  std::vector<std::string> worker_arguments;
};

struct CampaignRun {
  std::vector<TrialResult> trials;  // in index order
  CampaignSummary summary;
  double wall_s = 0.0;
  std::vector<std::filesystem::path> written;  // the campaign's own files in out_dir
};

// The folder of trial `index` below `root`: trial-007 (as many digits as
// the largest index of `trials` needs, at least 3).
std::filesystem::path trial_dir(const std::filesystem::path& root, std::size_t index,
                                std::size_t trials);

// Runs the campaign; throws std::runtime_error where its folders cannot be
// made. Progress goes to `progress`.
CampaignRun run_campaign(const CampaignSetup& setup, const Distributions& distributions,
                         CampaignProgress& progress);

// What --json prints: {"campaign": {the run's settings}, "summary",
// "not_yet_applied", "trials"}.
nlohmann::json campaign_json(const CampaignSetup& setup, const CampaignRun& run);

// What is printed without --json: the table, the failing trials with how
// to re-run each, and the distributions not yet applied.
std::string campaign_text(const CampaignSetup& setup, const CampaignRun& run);

}  // namespace firetrack::campaign
