// firetrack-campaign: randomised trials like the paper's test series. Each
// trial draws a world from the distributions, runs its incident through the
// real control code in a worker process (this program again, in its worker
// mode), and the campaign reports the figures over all of them
// (docs/simulator.md).
//
// Exit status: 0 the campaign ran (whatever its trials' outcomes), 2 bad
// arguments, configuration or distributions, 1 an unexpected error.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "default_config.hpp"
#include "firetrack/app/config/config.hpp"
#include "firetrack/campaign/campaign_run.hpp"
#include "firetrack/campaign/distributions.hpp"
#include "firetrack/campaign/trial_worker.hpp"
#include "firetrack/config/config_error.hpp"

namespace {

namespace campaign = firetrack::campaign;

constexpr int kExitUsage = 2;
constexpr std::size_t kMaxTrials = 100000;

struct Arguments {
  std::size_t trials = 0;
  std::uint64_t seed = 1;
  std::string config_path = default_campaign_config();
  std::string distributions_path;
  int jobs = 0;  // 0: one per core
  bool json = false;
  std::string out_dir;
  double trial_timeout_s = 600.0;
  std::optional<std::size_t> only_trial;
  bool distribution_keys = false;
  // The worker mode, and the tests' hooks into it.
  std::optional<std::size_t> worker_trial;
  std::string worker_dir;
  std::vector<std::size_t> crash_trials;
  std::vector<std::size_t> hang_trials;
};

bool contains(const std::vector<std::size_t>& list, std::size_t value) {
  return std::find(list.begin(), list.end(), value) != list.end();
}

std::filesystem::path absolute(const std::string& path) {
  return std::filesystem::absolute(path).lexically_normal();
}

// The worker: one trial, its files in --worker-dir.
int run_worker(const Arguments& arguments, const campaign::Distributions& distributions,
               const firetrack::app::FiretrackConfig& config) {
  campaign::WorkerSetup setup;
  setup.index = *arguments.worker_trial;
  setup.campaign_seed = arguments.seed;
  setup.config_path = arguments.config_path;
  setup.dir = arguments.worker_dir;
  if (contains(arguments.crash_trials, setup.index)) {
    setup.misbehaviour = campaign::WorkerMisbehaviour::crash;
  } else if (contains(arguments.hang_trials, setup.index)) {
    setup.misbehaviour = campaign::WorkerMisbehaviour::hang;
  }
  campaign::run_trial_worker(setup, distributions, config);
  return 0;
}

campaign::CampaignSetup campaign_setup(const Arguments& arguments) {
  campaign::CampaignSetup setup;
  setup.trials = arguments.trials;
  if (arguments.only_trial) {
    setup.trial_indices = {*arguments.only_trial};
  } else {
    for (std::size_t index = 0; index < arguments.trials; ++index) {
      setup.trial_indices.push_back(index);
    }
  }
  setup.seed = arguments.seed;
  setup.config_path = absolute(arguments.config_path);
  if (!arguments.distributions_path.empty()) {
    setup.distributions_path = absolute(arguments.distributions_path);
  }
  setup.jobs = arguments.jobs > 0 ? arguments.jobs
                                  : static_cast<int>(std::max(1L, ::sysconf(_SC_NPROCESSORS_ONLN)));
  setup.trial_timeout_s = arguments.trial_timeout_s;
  if (!arguments.out_dir.empty()) setup.out_dir = absolute(arguments.out_dir);
  setup.worker_executable = std::filesystem::read_symlink("/proc/self/exe");
  setup.worker_arguments = {"--config", setup.config_path.string()};
  if (setup.distributions_path) {
    setup.worker_arguments.insert(setup.worker_arguments.end(),
                                  {"--distributions", setup.distributions_path->string()});
  }
  for (const std::size_t index : arguments.crash_trials) {
    setup.worker_arguments.insert(setup.worker_arguments.end(),
                                  {"--test-crash-trial", std::to_string(index)});
  }
  for (const std::size_t index : arguments.hang_trials) {
    setup.worker_arguments.insert(setup.worker_arguments.end(),
                                  {"--test-hang-trial", std::to_string(index)});
  }
  return setup;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"firetrack-campaign: randomised trials through the real control code"};
  Arguments arguments;
  app.add_option("--trials", arguments.trials, "how many trials")
      ->check(CLI::Range(std::size_t{1}, kMaxTrials));
  app.add_option("--seed", arguments.seed,
                 "the campaign's seed: each trial's from it and its index")
      ->capture_default_str();
  app.add_option("--config", arguments.config_path, "controller configuration: what it believes")
      ->capture_default_str();
  app.add_option("--distributions", arguments.distributions_path,
                 "TOML: what the worlds are drawn from (default: the built-in ones, as "
                 "config/campaign.toml spells them out)");
  app.add_option("--jobs", arguments.jobs, "worker processes at once (default: one per core)")
      ->check(CLI::Range(1, 256));
  app.add_flag("--json", arguments.json, "print the summary and every trial as one JSON object");
  app.add_option("--out", arguments.out_dir,
                 "write each trial's scenario, draw and report, and the campaign's pictures, here");
  app.add_option("--trial-timeout", arguments.trial_timeout_s,
                 "wall seconds after which a trial's worker is killed and the trial is hung")
      ->check(CLI::Range(1.0, 86400.0))
      ->capture_default_str();
  app.add_option("--trial", arguments.only_trial,
                 "run only this trial (from 0) of the campaign, as it runs in the whole one");
  app.add_flag("--distribution-keys", arguments.distribution_keys,
               "print every key of the distributions file as Markdown, and exit");
  // The worker mode and the tests' hooks: not for a person.
  app.add_option("--worker-trial", arguments.worker_trial)->group("");
  app.add_option("--worker-dir", arguments.worker_dir)->group("");
  app.add_option("--test-crash-trial", arguments.crash_trials)->group("");
  app.add_option("--test-hang-trial", arguments.hang_trials)->group("");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);
    std::cerr << "firetrack-campaign: " << error.what() << "\n\n" << app.help();
    return kExitUsage;
  }
  if (arguments.distribution_keys) {
    std::cout << firetrack::config::markdown_reference(campaign::distributions_sections());
    return 0;
  }
  const bool worker = arguments.worker_trial.has_value();
  if (!worker && arguments.trials == 0) {
    std::cerr << "firetrack-campaign: --trials is required\n\n" << app.help();
    return kExitUsage;
  }
  if (arguments.only_trial && *arguments.only_trial >= arguments.trials) {
    std::cerr << "firetrack-campaign: --trial " << *arguments.only_trial
              << " is not a trial of --trials " << arguments.trials << " (they are 0 to "
              << arguments.trials - 1 << ")\n";
    return kExitUsage;
  }
  if (!arguments.out_dir.empty()) {
    // A folder that cannot be written is a bad argument, found before the run.
    std::error_code error;
    std::filesystem::create_directories(arguments.out_dir, error);
    if (error || !std::filesystem::is_directory(arguments.out_dir)) {
      std::cerr << "firetrack-campaign: --out: cannot create the folder " << arguments.out_dir
                << (error ? ": " + error.message() : "") << "\n";
      return kExitUsage;
    }
  }

  try {
    const firetrack::app::FiretrackConfig config =
        firetrack::app::load_config(arguments.config_path);
    const campaign::Distributions distributions =
        arguments.distributions_path.empty()
            ? campaign::Distributions{}
            : campaign::load_distributions(arguments.distributions_path);
    const auto problems = campaign::check_against_model(distributions, config.jet);
    if (!problems.empty()) {
      const std::string source =
          distributions.source.empty() ? std::string("built-in defaults") : distributions.source;
      for (const auto& problem : problems) {
        std::cerr << "firetrack-campaign: " << source << ": " << problem.to_string() << "\n";
      }
      return kExitUsage;
    }
    if (worker) return run_worker(arguments, distributions, config);

    const campaign::CampaignSetup setup = campaign_setup(arguments);
    campaign::CampaignProgress progress(std::cerr, setup.trial_indices.size(),
                                        ::isatty(STDERR_FILENO) == 1);
    const campaign::CampaignRun run = campaign::run_campaign(setup, distributions, progress);
    if (arguments.json) {
      std::cout << campaign::campaign_json(setup, run).dump(2) << "\n";
    } else {
      std::cout << campaign::campaign_text(setup, run);
    }
    if (setup.out_dir) {
      std::cerr << "written to " << setup.out_dir->string() << ":\n";
      for (const std::filesystem::path& path : run.written) {
        std::cerr << "  " << path.string() << "\n";
      }
      std::cerr << "  trial-*/ (each trial's " << campaign::kScenarioFile << ", "
                << campaign::kDrawFile << ", " << campaign::kReportFile << ", "
                << campaign::kLogFile << ")\n";
    }
    return 0;
  } catch (const firetrack::config::ConfigError& error) {
    std::cerr << "firetrack-campaign: " << error.what() << "\n";
    return kExitUsage;
  } catch (const std::invalid_argument& error) {
    std::cerr << "firetrack-campaign: " << error.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& error) {
    std::cerr << "firetrack-campaign: unexpected error: " << error.what() << "\n";
    return 1;
  }
}
