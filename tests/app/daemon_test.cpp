// The daemon's loop in-process, on the simulated world as fast as it runs:
// a whole incident, a stop while spraying, the cycle-time figures.

#include "firetrack/app/daemon/daemon.hpp"

#include <gtest/gtest.h>
#include <spdlog/logger.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <set>

#include "firetrack/app/daemon/aim_map_keeper.hpp"
#include "firetrack/app/daemon/cycle_stats.hpp"
#include "firetrack/app/daemon/daemon_section.hpp"
#include "firetrack/app/daemon/incident_event_feed.hpp"
#include "firetrack/app/daemon/journal_log.hpp"
#include "firetrack/app/records/event_reader.hpp"
#include "firetrack/sim/sim_world.hpp"

namespace firetrack::app {
namespace {

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

FiretrackConfig simulated(const char* scenario) {
  FiretrackConfig config = load_config(kSource / "config" / "sim.toml");
  config.devices->sim.scenario = kSource / "scenarios" / scenario;
  config.devices->sim.speed = 0.0;  // as fast as it runs
  return config;
}

class StateLog final : public CycleObserver {
 public:
  explicit StateLog(DaemonSignals& signals) : signals_(signals) {}
  void after_cycle(control::Controller& controller, const DaemonStatus& status) override {
    states.insert(controller.state());
    last = status;
    if (stop_in && controller.state() == *stop_in) signals_.stop.store(true);
  }
  void stopping(const control::Controller& controller,
                std::chrono::steady_clock::time_point) override {
    valve_open_when_stopping = controller.status().valve_open;
    stopped = true;
  }
  std::set<control::SupervisorState> states;
  DaemonStatus last;
  std::optional<control::SupervisorState> stop_in;
  bool stopped = false;
  bool valve_open_when_stopping = true;

 private:
  DaemonSignals& signals_;
};

TEST(Daemon, RunsAWholeIncidentAndStopsWhenItEnds) {
  FiretrackConfig config = simulated("paper_25_25.toml");
  config.control.incident.after_fires_out = control::AfterFiresOut::idle;
  DeviceSet devices(config);
  Daemon daemon(config, devices, {.exit_after_incident = true});
  DaemonSignals signals;
  StateLog log(signals);
  daemon.add_observer(log);
  EXPECT_EQ(daemon.run(signals), 0);
  using S = control::SupervisorState;
  for (S state : {S::idle, S::scan, S::locate, S::compensate, S::spray_track, S::soak, S::verify}) {
    EXPECT_TRUE(log.states.count(state)) << control::name(state);
  }
  EXPECT_EQ(daemon.status().incidents, 1u);
  // It stopped at the incident's end, not at the scenario's.
  EXPECT_LT(devices.world()->now_s(), devices.world()->scenario().duration_s);
  EXPECT_TRUE(log.stopped);
  EXPECT_GT(log.last.cycles.cycles, 100u);
  EXPECT_GT(log.last.cycles.p99_us, 0.0);
}

TEST(Daemon, AStopWhileSprayingClosesTheValveAndHaltsTheAxes) {
  const FiretrackConfig config = simulated("fault_estop.toml");  // a fire hard to put out
  DeviceSet devices(config);
  Daemon daemon(config, devices, {});
  DaemonSignals signals;
  StateLog log(signals);
  log.stop_in = control::SupervisorState::spray_track;
  daemon.add_observer(log);
  EXPECT_EQ(daemon.run(signals), 0);
  ASSERT_TRUE(log.states.count(control::SupervisorState::spray_track));
  EXPECT_FALSE(log.valve_open_when_stopping);
  sim::SimWorld& world = *devices.world();
  world.advance_to(world.now_s() + 0.01);  // the outputs take effect at the next device step
  EXPECT_FALSE(world.water().valve_open);
  EXPECT_TRUE(world.in_safe_state());
}

TEST(Daemon, RecordsTheIncidentsEventsSnapshotsAndSummary) {
  FiretrackConfig config = simulated("paper_25_25.toml");
  config.control.incident.after_fires_out = control::AfterFiresOut::idle;
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / "firetrack-daemon-records";
  std::filesystem::remove_all(folder);
  config.records.directory = folder;
  config.records.snapshot_period_s = 2.0;
  nlohmann::json summary;
  std::vector<std::string> kinds;
  std::size_t snapshots = 0;
  {
    records::IncidentLog log(config.records);
    IncidentEventFeed recording(log, config.records.snapshot_period_s);
    DeviceSet devices(config);
    Daemon daemon(config, devices, {.exit_after_incident = true});
    daemon.add_observer(recording);
    DaemonSignals signals;
    ASSERT_EQ(daemon.run(signals), 0);
  }
  std::vector<std::filesystem::path> incidents;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    incidents.push_back(entry.path());
  }
  ASSERT_EQ(incidents.size(), 1u);
  const records::EventsRead read = records::read_events(incidents[0] / "events.jsonl");
  ASSERT_TRUE(read.error.empty()) << read.error;
  EXPECT_FALSE(read.torn_tail_discarded);
  for (const std::string& line : read.lines) {
    kinds.push_back(nlohmann::json::parse(line).at("kind").get<std::string>());
  }
  for (const char* kind :
       {"incident_begin", "alarm", "transition", "detection", "aim", "location_estimate",
        "valve_open", "correction", "flame_out", "valve_closed", "snapshot", "incident_end"}) {
    EXPECT_NE(std::find(kinds.begin(), kinds.end(), kind), kinds.end()) << kind;
  }
  for (const auto& entry : std::filesystem::directory_iterator(incidents[0])) {
    snapshots += entry.path().filename().string().rfind("snapshot-", 0) == 0;
  }
  EXPECT_GE(snapshots, 3u);  // at detection and every 2 s of spraying
  std::ifstream file(incidents[0] / "summary.json");
  summary = nlohmann::json::parse(file);
  EXPECT_EQ(summary.at("outcome"), "extinguished");
  EXPECT_GT(summary.at("water_released_s").get<double>(), 3.0);
  EXPECT_EQ(summary.at("fires").size(), 1u);
  // duration_mono_s is on the lines' clock: the span from the first line
  // to the last, give or take the begin and end bookkeeping.
  const double first_s = nlohmann::json::parse(read.lines.front()).at("t_mono_s").get<double>();
  const double last_s = nlohmann::json::parse(read.lines.back()).at("t_mono_s").get<double>();
  EXPECT_NEAR(summary.at("duration_mono_s").get<double>(), last_s - first_s, 0.5);
  EXPECT_GT(summary.at("duration_s").get<double>(), 0.0);
}

// The map learned in one run is on disk after it, and the next run starts
// from it.
TEST(Daemon, KeepsTheLearnedAimMapAcrossRuns) {
  FiretrackConfig config = simulated("wrong_pressure.toml");
  config.control.incident.after_fires_out = control::AfterFiresOut::idle;
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "firetrack-daemon-aim-map.json";
  std::filesystem::remove(file);
  const AimMapStore store(file, config.control.aim_map);
  {
    DeviceSet devices(config);
    Daemon daemon(config, devices, {.exit_after_incident = true});
    AimMapKeeper keeper(store);
    daemon.add_observer(keeper);
    DaemonSignals signals;
    ASSERT_EQ(daemon.run(signals), 0);
  }
  const LoadedAimMap saved = store.load();
  ASSERT_FALSE(saved.warning) << *saved.warning;
  ASSERT_FALSE(saved.map.empty());
  // The learned jet beside it: the pairs of the incident's settled landings.
  ASSERT_FALSE(saved.jet.shots.empty());
  ASSERT_TRUE(saved.jet.drag_per_m);

  class FirstCycle final : public CycleObserver {
   public:
    void after_cycle(control::Controller& controller, const DaemonStatus&) override {
      if (!seen) {
        bins = controller.aim_map().bins().size();
        pairs = controller.jet_learning().shots().size();
        if (controller.jet_learning().fit())
          drag_per_m = controller.jet_learning().fit()->drag_per_m;
      }
      seen = true;
    }
    bool seen = false;
    std::size_t bins = 0;
    std::size_t pairs = 0;
    std::optional<double> drag_per_m;
  } first_cycle;
  DeviceSet devices(config);
  Daemon daemon(config, devices, {.exit_after_incident = true});
  AimMapKeeper keeper(store);
  daemon.add_observer(keeper);  // before the probe: it loads at the first cycle
  daemon.add_observer(first_cycle);
  DaemonSignals signals;
  ASSERT_EQ(daemon.run(signals), 0);
  EXPECT_EQ(first_cycle.bins, saved.map.bins().size());
  EXPECT_EQ(first_cycle.pairs, saved.jet.shots.size());
  // Fitted again at once from the pairs the run fitted one by one: the same
  // minimum.
  ASSERT_TRUE(first_cycle.drag_per_m);
  EXPECT_NEAR(*first_cycle.drag_per_m, *saved.jet.drag_per_m, 1e-4 * *saved.jet.drag_per_m);
}

// Bins stored beside a learned jet that the stored pairs no longer fit
// (the [jet] configuration changed since) would misaim: they are dropped,
// the pairs kept.
TEST(Daemon, DropsStoredBinsWhoseLearnedJetThePairsNoLongerFit) {
  FiretrackConfig config = simulated("paper_25_25.toml");
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("firetrack-daemon-aim-map-stale-" + std::to_string(::getpid()) + ".json");
  std::filesystem::remove(file);
  const AimMapStore store(file, config.control.aim_map);
  control::AimMap map(config.control.aim_map);
  map.learn({20.0, 20.0}, {0.0, 1.0});
  StoredJet jet;
  jet.shots = {{{45.0, 74.0}, {28.0, 28.0}}};
  jet.drag_per_m = 0.03;  // not what these pairs fit to with this configuration
  jet.nozzle_velocity_coefficient = 0.9;
  store.save(map, jet);
  DaemonSignals signals;
  class FirstCycle final : public CycleObserver {
   public:
    explicit FirstCycle(DaemonSignals& signals) : signals_(signals) {}
    void after_cycle(control::Controller& controller, const DaemonStatus&) override {
      if (seen) return;
      seen = true;
      bins = controller.aim_map().bins().size();
      pairs = controller.jet_learning().shots().size();
      signals_.stop = true;  // the first cycle is all this needs
    }
    bool seen = false;
    std::size_t bins = 99;
    std::size_t pairs = 0;

   private:
    DaemonSignals& signals_;
  } first_cycle(signals);
  {
    DeviceSet devices(config);
    Daemon daemon(config, devices, {});
    AimMapKeeper keeper(store);
    daemon.add_observer(keeper);  // before the probe: it loads at the first cycle
    daemon.add_observer(first_cycle);
    ASSERT_EQ(daemon.run(signals), 0);
  }
  std::filesystem::remove(file);
  EXPECT_TRUE(first_cycle.seen);
  EXPECT_EQ(first_cycle.bins, 0u);
  EXPECT_EQ(first_cycle.pairs, 1u);
}

// A map that cannot be saved is never silent: counted, the daemon's
// warning bit for BMS register 47 set, and the save at stop failing too.
TEST(Daemon, AnAimMapThatCannotBeSavedIsCountedAndWarned) {
  FiretrackConfig config = simulated("wrong_pressure.toml");
  config.control.incident.after_fires_out = control::AfterFiresOut::idle;
  const std::filesystem::path blocker =
      std::filesystem::temp_directory_path() /
      ("firetrack-daemon-aim-map-blocker-" + std::to_string(::getpid()));
  std::ofstream(blocker) << "a file where the map's folder would be";
  const AimMapStore store(blocker / "aim_map.json", config.control.aim_map);
  DeviceSet devices(config);
  Daemon daemon(config, devices, {.exit_after_incident = true});
  AimMapKeeper keeper(store, &daemon.warnings());
  daemon.add_observer(keeper);
  DaemonSignals signals;
  ASSERT_EQ(daemon.run(signals), 0);
  std::filesystem::remove(blocker);
  EXPECT_GE(keeper.failed_saves(), 1u);
  EXPECT_TRUE(keeper.last_save_failed());
  EXPECT_TRUE(daemon.warnings().present(DaemonWarning::aim_map_not_saved));
}

TEST(DaemonWarnings, BitsAreSetAndClearedOneByOne) {
  DaemonWarnings warnings;
  EXPECT_EQ(warnings.bits(), 0);
  warnings.set(DaemonWarning::aim_map_not_saved, true);
  EXPECT_EQ(warnings.bits(), 1);
  warnings.set(DaemonWarning::aim_map_not_saved, true);
  EXPECT_EQ(warnings.bits(), 1);
  warnings.set(DaemonWarning::aim_map_not_saved, false);
  EXPECT_FALSE(warnings.present(DaemonWarning::aim_map_not_saved));
}

TEST(CycleStats, MedianPercentileMaximumAndOverruns) {
  CycleStats stats(1000.0, 100);
  for (int i = 1; i <= 100; ++i) stats.record(static_cast<double>(i) * 20.0);  // 20 .. 2000 us
  const CycleSummary summary = stats.summary();
  EXPECT_NEAR(summary.p50_us, 1010.0, 20.0);
  EXPECT_NEAR(summary.p99_us, 1980.0, 20.0);
  EXPECT_EQ(summary.max_us, 2000.0);
  EXPECT_EQ(summary.overruns, 50u);  // 1020 .. 2000 us
  EXPECT_EQ(summary.cycles, 100u);
  // The window forgets; the overrun count does not.
  for (int i = 0; i < 100; ++i) stats.record(10.0);
  EXPECT_EQ(stats.summary().max_us, 10.0);
  EXPECT_EQ(stats.summary().overruns, 50u);
}

TEST(JournalSink, PriorityPrefixesAndRepeatsCountedNotPrinted) {
  std::vector<std::string> lines;
  auto now = std::chrono::steady_clock::time_point{};
  auto sink = std::make_shared<JournalSink>(
      std::chrono::seconds(10), [&](const std::string& line) { lines.push_back(line); },
      [&] { return now; });
  spdlog::logger logger("test", sink);
  logger.set_level(spdlog::level::debug);
  logger.error("valve: write failed");
  logger.info("scan -> locate");
  for (int i = 0; i < 5; ++i) logger.error("valve: write failed");
  now += std::chrono::seconds(11);
  logger.error("valve: write failed");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "<3>valve: write failed\n");
  EXPECT_EQ(lines[1], "<6>scan -> locate\n");
  EXPECT_EQ(lines[2], "<3>valve: write failed (and 5 times more before)\n");
}

TEST(JournalSink, WhatWasHeldBackIsPrintedAtStop) {
  std::vector<std::string> lines;
  auto now = std::chrono::steady_clock::time_point{};
  auto sink = std::make_shared<JournalSink>(
      std::chrono::seconds(10), [&](const std::string& line) { lines.push_back(line); },
      [&] { return now; });
  spdlog::logger logger("test", sink);
  logger.error("aim map not saved: disk full");
  logger.error("aim map not saved: disk full");
  logger.error("aim map not saved: disk full");
  logger.info("printed once, held back never");
  sink->report_held_back();
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[2],
            "<3>aim map not saved: disk full (and 2 times more since, not printed until now)\n");
  sink->report_held_back();  // once only
  EXPECT_EQ(lines.size(), 3u);
}

TEST(DaemonConfig, KeysAreReadAndCheckedWithTheirLines) {
  const FiretrackConfig config = load_config(kSource / "config" / "sim.toml");
  EXPECT_EQ(config.daemon.realtime_priority, 0);
  config::TomlDocument document = config::TomlDocument::parse(
      "[daemon]\nrealtime_priority = 120\nlog_level = \"loud\"\n", "d.toml");
  auto table = document.root().required_table("daemon");
  read_daemon_section(*table, ".");
  ASSERT_EQ(document.issues().size(), 2u);
  EXPECT_EQ(document.issues()[0].to_string().rfind("d.toml:2: daemon.realtime_priority", 0), 0u);
  EXPECT_EQ(document.issues()[1].to_string().rfind("d.toml:3: daemon.log_level", 0), 0u);
}

}  // namespace
}  // namespace firetrack::app
