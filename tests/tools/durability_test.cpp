// Durability (issue 8): firetrackd killed with SIGKILL at random moments of
// simulated incidents, again and again on the same records folder and aim
// map, as a site would see power cuts. After every kill: each incident
// record parses (a torn last line is the only loss allowed), every
// transition the daemon logged more than the group-commit window before
// the kill is in the record, and the aim map file is never corrupt.
//
// The kills run in kShards ctest tests of their own (records folder and aim
// map each), so that they can run side by side and each stays within the
// test timeout. FIRETRACK_DURABILITY_KILLS sets the kills per shard
// (default 25: 100 in all) and FIRETRACK_DURABILITY_SEED the random seed
// (default: from the clock, printed so that a failure can be replayed).

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "firetrack/app/calibration/aim_map_store.hpp"
#include "firetrack/app/config/config.hpp"
#include "firetrack/app/records/event_reader.hpp"
#include "firetrack/control/aim_map.hpp"
#include "run_process.hpp"
#include "sim_daemon_config.hpp"

namespace firetrack::testing_support {
namespace {

using namespace std::chrono_literals;

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);
// The records' group commit (docs/records.md) is 50 ms; the rest allows
// for the writer thread not being scheduled at once on a loaded machine.
constexpr auto kCommitWindow = 50ms;
constexpr auto kSchedulingAllowance = 200ms;
constexpr int kShards = 4;

long environment_number(const char* name, long fallback) {
  const char* text = std::getenv(name);
  return text ? std::strtol(text, nullptr, 10) : fallback;
}

struct LoggedTransition {
  std::chrono::steady_clock::time_point read_at;
  std::string from, to, reason;
};

std::vector<LoggedTransition> logged_transitions(const ChildProcess& daemon) {
  // "scan -> locate (flame_candidate)" or "... (reason): detail"
  static const std::regex pattern(R"(([a-z_]+) -> ([a-z_]+) \(([a-z_]+)\))");
  std::vector<LoggedTransition> found;
  for (const TimedLine& line : daemon.timed_lines()) {
    std::smatch match;
    if (std::regex_search(line.text, match, pattern)) {
      found.push_back({line.read_at, match[1], match[2], match[3]});
    }
  }
  return found;
}

std::optional<std::filesystem::path> incident_folder(const ChildProcess& daemon,
                                                     const std::filesystem::path& records) {
  // Only the line naming a new incident's folder, not the records' other
  // messages ("incident records: removed ...").
  static const std::regex pattern(R"(incident records: (\d{4}-\d\d-\d\dT\d\d-\d\d-\d\dZ-\d+))");
  std::optional<std::filesystem::path> folder;
  for (const TimedLine& line : daemon.timed_lines()) {
    std::smatch match;
    if (std::regex_search(line.text, match, pattern)) folder = records / match[1].str();
  }
  return folder;
}

// How long one incident takes here and now, from the daemon's start to the
// aim map's save after it (the map learns in every incident of this
// world): one run, not killed, on the shard's own files. Falls back to
// 4000 ms (an idle machine's figure before) when no save is seen in 30 s.
long measured_incident_ms(const std::filesystem::path& config_path,
                          const std::filesystem::path& records) {
  const auto started = std::chrono::steady_clock::now();
  ChildProcess daemon({built_executable("firetrackd"), "--config", config_path.string(),
                       "--records", records.string()});
  const bool saved = daemon.wait_for_line("aim map saved", 30s);
  const auto took = std::chrono::steady_clock::now() - started;
  daemon.send_signal(SIGTERM);
  daemon.wait_for_exit(10s);
  if (!saved) return 4000;
  return static_cast<long>(std::chrono::duration_cast<std::chrono::milliseconds>(took).count());
}

class Durability : public ::testing::TestWithParam<int> {};

TEST_P(Durability, SigkillAtRandomMomentsLosesNothingCommittedAndCorruptsNothing) {
  const int shard = GetParam();
  const long kills = environment_number("FIRETRACK_DURABILITY_KILLS", 25);
  // A fixed seed, printed, so that a failing run's kill moments can be
  // drawn again (FIRETRACK_DURABILITY_SEED draws others). The moments are
  // wall-clock delays, so the same seed kills at nearly, not exactly, the
  // same points of the incident.
  const auto seed =
      static_cast<unsigned>(environment_number("FIRETRACK_DURABILITY_SEED", 20261224)) +
      static_cast<unsigned>(shard);
  std::printf("durability shard %d: %ld kills, seed %u\n", shard, kills, seed);
  std::mt19937 random(seed);

  // Named by the process too: another checkout's suite may run at once.
  const std::string name = text_of("firetrackd-durability-", shard, "-", ::getpid());
  const std::filesystem::path config_path = sim_config(name + ".toml", "paper_25_25.toml", 0.0);
  const std::filesystem::path aim_map_path =
      std::filesystem::temp_directory_path() / (name + ".toml.aim_map.json");
  const std::filesystem::path records = fresh_folder(name + "-records");
  const app::FiretrackConfig config = app::load_config(config_path);
  {
    // A map learned before: every kill must leave it whole, old or new.
    control::AimMap learned(config.control.aim_map);
    learned.restore({{22, 6, 0.1, 0.8, 2}});
    app::AimMapStore(aim_map_path, config.control.aim_map).save(learned);
  }
  // As fast as the simulation runs, so an incident's wall time follows the
  // machine and the code (about 4 s on an idle machine before the jet
  // detector was made cheaper): the kills fall anywhere over 1.25 times the
  // incident measured now (at most 5 s, as before, so a loaded machine's
  // long incidents do not stretch the test), before it, in it, or after it
  // in idle (some while the aim map is being saved).
  const long incident_ms = measured_incident_ms(config_path, records);
  std::uniform_int_distribution<long> kill_after_ms(50,
                                                    std::clamp(incident_ms * 5 / 4, 1000L, 5000L));

  int records_checked = 0;
  int records_not_yet_written = 0;
  int torn_tails = 0;
  int map_saves = 0;
  std::size_t transitions_checked = 0;
  auto smallest_margin = std::chrono::steady_clock::duration::max();
  for (long kill = 0; kill < kills; ++kill) {
    ChildProcess daemon({built_executable("firetrackd"), "--config", config_path.string(),
                         "--records", records.string()});
    daemon.read_for(std::chrono::milliseconds(kill_after_ms(random)));
    const auto killed_at = std::chrono::steady_clock::now();
    daemon.send_signal(SIGKILL);
    ASSERT_TRUE(daemon.wait_for_exit(10s)) << "kill " << kill;
    SCOPED_TRACE(testing::Message() << "kill " << kill << " (seed " << seed << ")");

    // The aim map: whole (the old map or the new, never half), never gone.
    ASSERT_TRUE(std::filesystem::exists(aim_map_path));
    const app::LoadedAimMap loaded = app::AimMapStore(aim_map_path, config.control.aim_map).load();
    ASSERT_FALSE(loaded.warning) << *loaded.warning;
    ASSERT_FALSE(loaded.map.empty());
    map_saves += daemon.standard_error().find("aim map saved") != std::string::npos ? 1 : 0;

    const std::optional<std::filesystem::path> folder = incident_folder(daemon, records);
    if (!folder) continue;  // killed before the alarm
    std::vector<nlohmann::json> recorded;
    if (std::filesystem::exists(*folder / "events.jsonl")) {
      const app::records::EventsRead read = app::records::read_events(*folder / "events.jsonl");
      ASSERT_TRUE(read.error.empty()) << read.error;
      ++records_checked;
      torn_tails += read.torn_tail_discarded ? 1 : 0;
      for (const std::string& line : read.lines) {
        recorded.push_back(nlohmann::json::parse(line));  // throws on a broken line
      }
    } else {
      // Killed between the alarm and the writer thread's first write: an
      // empty record, which is only right if nothing was due on the disk
      // yet (the check below).
      ++records_not_yet_written;
    }
    if (std::filesystem::exists(*folder / "summary.json")) {
      std::ifstream summary(*folder / "summary.json");
      const nlohmann::json parsed = nlohmann::json::parse(summary, nullptr, false);
      EXPECT_FALSE(parsed.is_discarded()) << (*folder / "summary.json").string();
    }
    // Committed: every transition logged well before the kill.
    std::size_t next = 0;
    for (const LoggedTransition& logged : logged_transitions(daemon)) {
      if (logged.read_at > killed_at - kCommitWindow - kSchedulingAllowance) continue;
      // Alarm and later only: the record begins with the incident.
      if (logged.reason == "reset" || logged.reason == "maintenance_requested") continue;
      const auto found = std::find_if(
          recorded.begin() + static_cast<std::ptrdiff_t>(std::min(next, recorded.size())),
          recorded.end(), [&](const nlohmann::json& event) {
            return event.value("kind", "") == "transition" &&
                   event.value("from", "") == logged.from && event.value("to", "") == logged.to &&
                   event.value("reason", "") == logged.reason;
          });
      ASSERT_NE(found, recorded.end())
          << logged.from << " -> " << logged.to << " (" << logged.reason << ") was logged "
          << std::chrono::duration_cast<std::chrono::milliseconds>(killed_at - logged.read_at)
                 .count()
          << " ms before the kill but is not in " << (*folder / "events.jsonl").string();
      next = static_cast<std::size_t>(found - recorded.begin()) + 1;
      ++transitions_checked;
      smallest_margin = std::min(smallest_margin, killed_at - logged.read_at);
    }
  }
  std::printf(
      "durability shard %d: an incident took %ld ms, %ld kills, %d incident records checked (%d "
      "with a torn last line), "
      "%d killed before their first write, %zu transitions found committed (the closest %lld ms "
      "before its kill), the aim map saved "
      "in %d runs and whole after every kill\n",
      shard, incident_ms, kills, records_checked, torn_tails, records_not_yet_written,
      transitions_checked,
      static_cast<long long>(
          std::chrono::duration_cast<std::chrono::milliseconds>(smallest_margin).count()),
      map_saves);
  EXPECT_GT(records_checked, kills / 2) << "too few kills landed in an incident";
}

INSTANTIATE_TEST_SUITE_P(Shards, Durability, ::testing::Range(0, kShards));

}  // namespace
}  // namespace firetrack::testing_support
