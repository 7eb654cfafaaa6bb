// The incident log on a real file system: events reach the disk within the
// group commit window, summary.json appears whole or not at all, the
// shutdown flush, folders and their numbering.

#include "firetrack/app/records/incident_log.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <regex>

#include "fake_record_files.hpp"
#include "test_support.hpp"

namespace firetrack::app::records {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::begin_now;
using testing::config_in;
using testing::events_in;
using testing::FakeRecordFiles;
using testing::FileOp;
using testing::of_kind;
using testing::TempDir;
using testing::wait_until;

TEST(IncidentLog, AnEventReachesTheDiskWithoutAnyFlush) {
  TempDir dir;
  IncidentLog log(config_in(dir.path()));
  const std::string folder = begin_now(log);
  ASSERT_FALSE(folder.empty());
  EXPECT_EQ(log.status().current_folder, folder);
  ASSERT_TRUE(log.event("alarm", {{"input", "fire_alarm"}}));
  const auto path = dir.path() / folder / "events.jsonl";
  // events_written counts lines only once fsynced.
  ASSERT_TRUE(wait_until([&] { return log.status().events_written >= 2; }));
  const auto alarms = of_kind(events_in(path), "alarm");
  ASSERT_EQ(alarms.size(), 1u);
  EXPECT_EQ(alarms[0]["input"], "fire_alarm");
  EXPECT_EQ(log.status().write_errors, 0u);
}

TEST(IncidentLog, EveryLineHasSeqTimesAndKind) {
  TempDir dir;
  IncidentLog log(config_in(dir.path()));
  const std::string folder = begin_now(log);
  const RecordTime at{hal::Timestamp(std::chrono::milliseconds(5'000'250)),
                      std::chrono::system_clock::time_point(std::chrono::seconds(1797280265))};
  log.event(at, "detection", {{"candidates", 2}});
  log.event("aim", {{"azimuth_deg", 10.0}});
  log.event("valve_open", json::object());
  ASSERT_TRUE(wait_until([&] { return log.status().events_written >= 4; }));
  const auto events = events_in(dir.path() / folder / "events.jsonl");
  ASSERT_EQ(events.size(), 4u);
  const std::regex iso(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z)");
  for (std::size_t index = 0; index < events.size(); ++index) {
    EXPECT_EQ(events[index]["seq"], index);
    EXPECT_TRUE(events[index]["t_mono_s"].is_number());
    EXPECT_TRUE(std::regex_match(events[index]["t_wall"].get<std::string>(), iso));
  }
  EXPECT_EQ(events[0]["kind"], "incident_begin");
  EXPECT_EQ(events[0]["folder"], folder);
  EXPECT_EQ(events[1]["kind"], "detection");
  EXPECT_DOUBLE_EQ(events[1]["t_mono_s"].get<double>(), 5000.25);
  EXPECT_EQ(events[1]["t_wall"], "2026-12-14T20:31:05.000Z");
  EXPECT_EQ(events[1]["candidates"], 2);
  EXPECT_EQ(events[2]["kind"], "aim");
  EXPECT_EQ(events[3]["kind"], "valve_open");
}

TEST(IncidentLog, FsyncsAreAtLeastAGroupCommitApart) {
  TempDir dir;
  FakeRecordFiles files;
  RecordsConfig config = config_in(dir.path());
  config.group_commit_ms = 50;
  IncidentLog log(config, files);
  const std::string folder = begin_now(log);
  // Events for 400 ms, one every 2 ms: without group commit, ~200 fsyncs.
  const auto started = std::chrono::steady_clock::now();
  const auto until = started + 400ms;
  int sent = 0;
  while (std::chrono::steady_clock::now() < until) {
    log.event("correction", {{"n", sent++}});
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  const auto elapsed = std::chrono::steady_clock::now() - started;
  // A commit is due group_commit_ms after the last one began, so over the
  // elapsed time there are at most elapsed / 50 ms of them, plus the first
  // and the flush's. One-sided: a busy machine can only lengthen the
  // elapsed time or thin the commits, never fail the bound (the gaps
  // between single writes it can shorten, which is why they are not
  // asserted).
  const auto writes = files.call_times(FileOp::write, "events.jsonl");
  ASSERT_GE(writes.size(), 2u);
  const auto intervals = static_cast<std::size_t>(elapsed / 50ms);
  EXPECT_LE(writes.size(), intervals + 2) << "over " << elapsed / 1ms << " ms";
  EXPECT_LT(writes.size(), static_cast<std::size_t>(sent)) << "no two events shared a commit";
  EXPECT_LE(files.calls(FileOp::sync), static_cast<int>(writes.size()) + 2);
  EXPECT_EQ(of_kind(events_in(dir.path() / folder / "events.jsonl"), "correction").size(),
            static_cast<std::size_t>(sent));
}

TEST(IncidentLog, QueuedLinesGoOutInOneWrite) {
  TempDir dir;
  FakeRecordFiles files;
  IncidentLog log(config_in(dir.path()), files);
  files.block(FileOp::write, "events.jsonl");
  const std::string folder = begin_now(log);
  ASSERT_TRUE(files.wait_until_blocked());  // the begin line's write
  const int writes_before = files.calls(FileOp::write);
  for (int index = 0; index < 100; ++index) log.event("detection", {{"n", index}});
  files.release();
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  EXPECT_EQ(files.calls(FileOp::write), writes_before + 1);
  EXPECT_EQ(events_in(dir.path() / folder / "events.jsonl").size(), 101u);
}

TEST(IncidentLog, TheSummaryIsNeverSeenHalfWritten) {
  TempDir dir;
  FakeRecordFiles files;
  IncidentLog log(config_in(dir.path()), files);
  const std::string folder = begin_now(log);
  log.event("incident_end", {{"reason", "fires_out"}});
  json summary = {{"fires", json::array()}, {"result", "out"}};
  for (int index = 0; index < 200; ++index) {
    summary["fires"].push_back({{"id", index}, {"x_m", index * 0.5}, {"y_m", -index * 0.25}});
  }
  files.block(FileOp::write, "summary.json.tmp", 100);  // stop after 100 bytes
  ASSERT_TRUE(log.end_incident(summary));
  EXPECT_EQ(log.status().current_folder, "");
  ASSERT_TRUE(files.wait_until_blocked());
  const auto final_path = dir.path() / folder / "summary.json";
  EXPECT_FALSE(std::filesystem::exists(final_path));
  EXPECT_EQ(std::filesystem::file_size(dir.path() / folder / "summary.json.tmp"), 100u);
  files.release();
  ASSERT_TRUE(wait_until([&] { return std::filesystem::exists(final_path); }));
  EXPECT_EQ(json::parse(testing::file_text(final_path)), summary);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / folder / "summary.json.tmp"));
  // The rename is made durable: the folder is fsynced after it.
  EXPECT_GE(files.calls(FileOp::sync_directory), 1);
}

TEST(IncidentLog, AReaderPollingTheSummaryOnlyEverSeesItWhole) {
  TempDir dir;
  IncidentLog log(config_in(dir.path()));
  const std::string folder = begin_now(log);
  json summary = {{"padding", std::string(2'000'000, 'x')}};
  const auto final_path = dir.path() / folder / "summary.json";
  std::atomic<bool> done{false};
  int partial_reads = 0;
  std::thread reader([&] {
    while (!done.load()) {
      if (!std::filesystem::exists(final_path)) continue;
      const std::string text = testing::file_text(final_path);
      if (!text.empty() && !json::accept(text)) ++partial_reads;
    }
  });
  log.end_incident(summary);
  EXPECT_TRUE(wait_until([&] { return std::filesystem::exists(final_path); }));
  done.store(true);
  reader.join();
  EXPECT_EQ(partial_reads, 0);
  EXPECT_EQ(json::parse(testing::file_text(final_path)), summary);
}

TEST(IncidentLog, FlushForShutdownLeavesEverythingOnTheDisk) {
  TempDir dir;
  IncidentLog log(config_in(dir.path()));
  const std::string folder = begin_now(log);
  for (int index = 0; index < 50; ++index) log.event("aim", {{"n", index}});
  ASSERT_TRUE(log.flush_for_shutdown(500ms));
  // No waiting: the flush has returned, so the lines are there.
  EXPECT_EQ(events_in(dir.path() / folder / "events.jsonl").size(), 51u);
  EXPECT_EQ(log.status().events_written, 51u);
}

TEST(IncidentLog, FlushForShutdownGivesUpAtItsDeadlineOnAStuckDisk) {
  TempDir dir;
  FakeRecordFiles files;
  IncidentLog log(config_in(dir.path()), files);
  files.block(FileOp::sync, "events.jsonl");
  begin_now(log);
  log.event("aim", json::object());
  ASSERT_TRUE(files.wait_until_blocked());
  // The sync stays blocked until released below: returning at all is
  // giving up at the deadline (a flush that waited for the disk would hang
  // until ctest's timeout). No stopwatch.
  EXPECT_FALSE(log.flush_for_shutdown(200ms));
  files.release();
  EXPECT_TRUE(log.flush_for_shutdown(5s));
}

TEST(IncidentLog, EventsOutsideAnIncidentAreRefusedAndCounted) {
  TempDir dir;
  IncidentLog log(config_in(dir.path()));
  EXPECT_FALSE(log.event("fault", {{"reason", "estop"}}));
  EXPECT_FALSE(log.end_incident(json::object()));
  EXPECT_EQ(log.status().calls_outside_incident, 1u);
  EXPECT_EQ(log.status().events_dropped, 0u);
}

TEST(IncidentLog, ANewIncidentEndsTheOpenOneWithAnIncompleteSummary) {
  TempDir dir;
  IncidentLog log(config_in(dir.path()));
  const std::string first = begin_now(log);
  log.event("alarm", json::object());
  const std::string second = begin_now(log);
  EXPECT_NE(first, second);
  EXPECT_EQ(log.status().current_folder, second);
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  const json summary = json::parse(testing::file_text(dir.path() / first / "summary.json"));
  EXPECT_EQ(summary["complete"], false);
  EXPECT_EQ(of_kind(events_in(dir.path() / first / "events.jsonl"), "alarm").size(), 1u);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / second / "events.jsonl"));
}

TEST(IncidentLog, IncidentNumbersContinueAfterTheFoldersAlreadyThere) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "2026-01-02T03-04-05Z-0041");
  std::filesystem::create_directories(dir.path() / "lost+found");
  IncidentLog log(config_in(dir.path()));
  const RecordTime at{hal::Timestamp{},
                      std::chrono::system_clock::time_point(std::chrono::seconds(1797280265))};
  EXPECT_EQ(log.begin_incident(at.monotonic, at.wall), "2026-12-14T20-31-05Z-0042");
  EXPECT_EQ(log.begin_incident(at.monotonic, at.wall), "2026-12-14T20-31-05Z-0043");
}

TEST(IncidentLog, TheRecordsDirectoryIsCreatedWhereMissing) {
  TempDir dir;
  IncidentLog log(config_in(dir.path() / "var" / "incidents"));
  const std::string folder = begin_now(log);
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "var" / "incidents" / folder / "events.jsonl"));
}

}  // namespace
}  // namespace firetrack::app::records
