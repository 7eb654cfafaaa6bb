#include "firetrack/campaign/campaign_run.hpp"

#include <stdlib.h>

#include <chrono>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "firetrack/campaign/campaign_pictures.hpp"
#include "firetrack/campaign/process_pool.hpp"
#include "firetrack/campaign/trial_draw.hpp"
#include "firetrack/campaign/trial_random.hpp"
#include "firetrack/campaign/trial_worker.hpp"

namespace firetrack::campaign {
namespace {

constexpr std::size_t kHistogramBins = 30;

std::optional<nlohmann::json> read_json(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) return std::nullopt;
  try {
    return nlohmann::json::parse(file);
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

// The log's last line that says something: what a failing worker said
// last.
std::string last_line(const std::filesystem::path& log) {
  std::ifstream file(log);
  std::string line;
  std::string last;
  while (std::getline(file, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

TrialResult result_of(const std::filesystem::path& dir, std::size_t index, std::uint64_t seed,
                      const ProcessEnd& end) {
  nlohmann::json draw = read_json(dir / kDrawFile).value_or(nlohmann::json());
  if (end.how == ProcessEnd::How::timed_out) {
    return failed_trial(index, seed, std::move(draw), kHung, end.describe());
  }
  if (end.how == ProcessEnd::How::exited && end.exit_code == 0) {
    if (const std::optional<nlohmann::json> report = read_json(dir / kReportFile)) {
      return result_from_report(index, seed, std::move(draw), *report);
    }
    return failed_trial(index, seed, std::move(draw), kCrashed,
                        "the worker ended without a report");
  }
  std::string detail = end.describe();
  if (const std::string said = last_line(dir / kLogFile); !said.empty()) detail += ": " + said;
  return failed_trial(index, seed, std::move(draw), kCrashed, std::move(detail));
}

// A folder for the trials when the campaign keeps none: removed at the end.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "firetrack-campaign-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("cannot make a temporary folder for the trials");
    }
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

std::vector<double> present(const std::vector<TrialResult>& trials,
                            std::optional<double> TrialResult::*member) {
  std::vector<double> values;
  for (const TrialResult& trial : trials) {
    if (trial.*member) values.push_back(*(trial.*member));
  }
  return values;
}

void write_outputs(const CampaignSetup& setup, CampaignRun& run) {
  const std::filesystem::path& out = *setup.out_dir;
  const std::vector<double> errors = present(run.trials, &TrialResult::final_landing_error_m);
  const std::vector<double> on_target = present(run.trials, &TrialResult::water_on_target_s);
  const std::filesystem::path histogram = out / "final_landing_error.png";
  if (write_histogram(histogram, errors,
                      {"final landing error", "final landing error, m",
                       round_bin_width(errors, kHistogramBins), false})) {
    run.written.push_back(histogram);
  }
  const std::filesystem::path distribution = out / "water_on_target.png";
  if (write_histogram(distribution, on_target,
                      {"alarm to water on target", "time from the alarm, s",
                       round_bin_width(on_target, kHistogramBins), true})) {
    run.written.push_back(distribution);
  }
  const std::filesystem::path json = out / "campaign.json";
  std::ofstream(json) << campaign_json(setup, run).dump(2) << "\n";
  run.written.push_back(json);
  const std::filesystem::path text = out / "summary.txt";
  std::ofstream(text) << campaign_text(setup, run);
  run.written.push_back(text);
}

std::string fixed(double value, int decimals) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(decimals) << value;
  return text.str();
}

}  // namespace

std::filesystem::path trial_dir(const std::filesystem::path& root, std::size_t index,
                                std::size_t trials) {
  const std::size_t digits =
      std::max<std::size_t>(3, std::to_string(trials > 0 ? trials - 1 : 0).size());
  std::ostringstream name;
  name << "trial-" << std::setw(static_cast<int>(digits)) << std::setfill('0') << index;
  return root / name.str();
}

CampaignRun run_campaign(const CampaignSetup& setup, const Distributions& distributions,
                         CampaignProgress& progress) {
  const auto started = std::chrono::steady_clock::now();
  std::optional<ScratchDir> scratch;
  if (!setup.out_dir) scratch.emplace();
  const std::filesystem::path root = setup.out_dir ? *setup.out_dir : scratch->path();
  std::vector<ProcessJob> jobs;
  std::vector<std::filesystem::path> dirs;
  for (const std::size_t index : setup.trial_indices) {
    const std::filesystem::path dir = trial_dir(root, index, setup.trials);
    std::filesystem::create_directories(dir);
    // A trial's files from an earlier campaign in the same folder must not
    // pass for this one's.
    for (const char* name : {kScenarioFile, kDrawFile, kReportFile}) {
      std::filesystem::remove(dir / name);
    }
    ProcessJob job;
    job.argv = {setup.worker_executable.string(),
                "--worker-trial",
                std::to_string(index),
                "--worker-dir",
                dir.string(),
                "--seed",
                std::to_string(setup.seed)};
    job.argv.insert(job.argv.end(), setup.worker_arguments.begin(), setup.worker_arguments.end());
    job.log_file = dir / kLogFile;
    jobs.push_back(std::move(job));
    dirs.push_back(dir);
  }
  CampaignRun run;
  std::vector<std::optional<TrialResult>> results(jobs.size());
  run_processes(
      jobs, setup.jobs, setup.trial_timeout_s, [&](std::size_t job, const ProcessEnd& end) {
        const std::size_t index = setup.trial_indices[job];
        TrialResult result = result_of(dirs[job], index, trial_seed(setup.seed, index), end);
        result.wall_s = end.wall_s;
        progress.trial_ended(result);
        results[job] = std::move(result);
      });
  progress.finish();
  for (std::optional<TrialResult>& result : results) run.trials.push_back(std::move(*result));
  run.summary = summarise(run.trials, distributions.trial.flow_l_per_s);
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (setup.out_dir) write_outputs(setup, run);
  return run;
}

nlohmann::json campaign_json(const CampaignSetup& setup, const CampaignRun& run) {
  nlohmann::json trials = nlohmann::json::array();
  for (const TrialResult& trial : run.trials) {
    nlohmann::json entry = to_json(trial);
    if (setup.out_dir) entry["dir"] = trial_dir(*setup.out_dir, trial.index, setup.trials).string();
    trials.push_back(std::move(entry));
  }
  return {{"campaign",
           {{"trials", run.trials.size()},
            {"seed", setup.seed},
            {"config", setup.config_path.string()},
            {"distributions", setup.distributions_path ? setup.distributions_path->string()
                                                       : std::string("built-in defaults")},
            {"jobs", setup.jobs},
            {"trial_timeout_s", setup.trial_timeout_s},
            {"wall_s", run.wall_s}}},
          {"summary", to_json(run.summary)},
          {"not_yet_applied", not_yet_applied()},
          {"trials", std::move(trials)}};
}

std::string campaign_text(const CampaignSetup& setup, const CampaignRun& run) {
  std::ostringstream text;
  text << "firetrack-campaign: " << run.trials.size() << " trials, seed " << setup.seed
       << ", config " << setup.config_path.string() << ", distributions "
       << (setup.distributions_path ? setup.distributions_path->string()
                                    : std::string("built-in defaults"))
       << ", " << setup.jobs << " jobs, " << fixed(run.wall_s, 1) << " s\n\n";
  text << summary_table(run.summary);
  bool any_failed = false;
  for (const TrialResult& trial : run.trials) {
    if (trial.cause == kExtinguished) continue;
    if (!any_failed) text << "\nfailing trials:\n";
    any_failed = true;
    text << "  trial " << trial.index << " (seed " << trial.seed << "): " << trial.cause;
    if (trial.draw.is_object() && trial.draw.contains("fire")) {
      const nlohmann::json& fire = trial.draw["fire"];
      text << ", fire at (" << fixed(fire.value("x_m", 0.0), 1) << ", "
           << fixed(fire.value("y_m", 0.0), 1) << ") m";
    }
    if (trial.final_landing_error_m) {
      text << ", final landing error " << fixed(*trial.final_landing_error_m, 2) << " m";
    }
    if (!trial.detail.empty()) text << ": " << trial.detail;
    text << "\n";
    if (setup.out_dir) {
      text << "    firetrack-sim --scenario "
           << (trial_dir(*setup.out_dir, trial.index, setup.trials) / kScenarioFile).string()
           << " --config " << setup.config_path.string() << "\n";
    } else {
      text << "    re-run alone: firetrack-campaign --trial " << trial.index << " --seed "
           << setup.seed << " --trials " << setup.trials << " --out DIR (same --config and "
           << "--distributions)\n";
    }
  }
  text << "\nnot yet applied (drawn, but the world has no key for them yet):\n";
  for (const std::string& pending : not_yet_applied()) text << "  " << pending << "\n";
  return text.str();
}

}  // namespace firetrack::campaign
