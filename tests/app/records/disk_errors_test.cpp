// A full or failing disk never stops the caller: the calls return at once
// and never throw, errors are counted and reported, lines wait in order
// and reach the disk once it works again.

#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <future>

#include "fake_record_files.hpp"
#include "firetrack/app/records/incident_log.hpp"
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

// Every line's seq, in file order, is 0, 1, 2, ...
void expect_consecutive(const std::vector<json>& events) {
  for (std::size_t index = 0; index < events.size(); ++index) {
    ASSERT_EQ(events[index]["seq"], index) << events[index].dump();
  }
}

class DiskErrors : public ::testing::TestWithParam<int> {};

TEST_P(DiskErrors, WritesFailCountedThenEveryLineArrivesInOrder) {
  const int error = GetParam();
  TempDir dir;
  FakeRecordFiles files;
  IncidentLog log(config_in(dir.path()), files);
  files.fail(FileOp::write, error, "events.jsonl");
  const std::string folder = begin_now(log);
  for (int index = 0; index < 20; ++index) {
    EXPECT_TRUE(log.event("aim", {{"n", index}}));  // queued, whatever the disk does
  }
  ASSERT_TRUE(wait_until([&] { return log.status().write_errors >= 3; }));  // retried
  const IncidentLogStatus failing = log.status();
  EXPECT_EQ(failing.events_written, 0u);
  EXPECT_EQ(failing.events_dropped, 0u);
  EXPECT_NE(failing.last_error.find("events.jsonl"), std::string::npos) << failing.last_error;
  EXPECT_NE(failing.last_error.find(error == ENOSPC ? "ENOSPC" : "EIO"), std::string::npos)
      << failing.last_error;

  files.stop_failing();
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  const auto events = events_in(dir.path() / folder / "events.jsonl");
  ASSERT_EQ(events.size(), 21u);
  expect_consecutive(events);
  EXPECT_EQ(log.status().events_written, 21u);
}

INSTANTIATE_TEST_SUITE_P(NoSpaceAndIoError, DiskErrors, ::testing::Values(ENOSPC, EIO));

TEST(DiskErrorsOnFsync, AFailedFsyncIsCountedAndRetried) {
  TempDir dir;
  FakeRecordFiles files;
  IncidentLog log(config_in(dir.path()), files);
  files.fail(FileOp::sync, EIO, "events.jsonl");
  const std::string folder = begin_now(log);
  log.event("valve_open", json::object());
  ASSERT_TRUE(wait_until([&] { return log.status().write_errors >= 2; }));
  EXPECT_EQ(log.status().events_written, 0u);  // written, but not known to be durable
  files.stop_failing();
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  EXPECT_EQ(log.status().events_written, 2u);
  const auto events = events_in(dir.path() / folder / "events.jsonl");
  ASSERT_EQ(events.size(), 2u);  // not written twice
  expect_consecutive(events);
}

TEST(DiskErrorsMidWrite, AShortWriteLeavesATornTailThatIsCompletedLater) {
  TempDir dir;
  FakeRecordFiles files;
  IncidentLog log(config_in(dir.path()), files);
  files.fail(FileOp::write, ENOSPC, "events.jsonl", 30);  // 30 bytes fit, then the disk is full
  const std::string folder = begin_now(log);
  log.event("alarm", {{"text", std::string(100, 'a')}});
  const auto path = dir.path() / folder / "events.jsonl";
  ASSERT_TRUE(wait_until([&] { return log.status().write_errors >= 2; }));
  const EventsRead torn = read_events(path);
  EXPECT_TRUE(torn.lines.empty());
  EXPECT_TRUE(torn.torn_tail_discarded);
  EXPECT_EQ(torn.torn_tail_bytes, 30u);

  files.stop_failing();
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  const EventsRead whole = read_events(path);
  EXPECT_FALSE(whole.torn_tail_discarded);
  const auto events = events_in(path);
  ASSERT_EQ(events.size(), 2u);
  expect_consecutive(events);
  EXPECT_EQ(events[1]["text"], std::string(100, 'a'));
}

TEST(DiskErrorsNoSpace, AFullDiskRemovesTheOldestIncidentButNeverTheCurrent) {
  TempDir dir;
  const auto old_folder = dir.path() / "2026-01-01T00-00-00Z-0001";
  const auto older_folder = dir.path() / "2025-01-01T00-00-00Z-0000";
  std::filesystem::create_directories(old_folder);
  std::filesystem::create_directories(older_folder);
  FakeRecordFiles files;
  IncidentLog log(config_in(dir.path()), files);
  files.fail(FileOp::write, ENOSPC, "events.jsonl");
  const std::string folder = begin_now(log);
  log.event("alarm", json::object());
  ASSERT_TRUE(wait_until([&] { return !std::filesystem::exists(older_folder); }));
  // Once per spell of failures: further retries remove nothing more.
  ASSERT_TRUE(wait_until([&] { return log.status().write_errors >= 5; }));
  EXPECT_TRUE(std::filesystem::exists(old_folder));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / folder));
  files.stop_failing();
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  EXPECT_EQ(events_in(dir.path() / folder / "events.jsonl").size(), 2u);
}

TEST(DiskErrorsReadOnly, AFolderThatCannotBeCreatedIsRetried) {
  TempDir dir;
  FakeRecordFiles files;
  IncidentLog log(config_in(dir.path()), files);
  files.fail(FileOp::make_directories, EROFS);
  const std::string folder = begin_now(log);
  log.event("alarm", json::object());
  ASSERT_TRUE(wait_until([&] { return log.status().write_errors >= 2; }));
  EXPECT_NE(log.status().last_error.find("EROFS"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / folder));
  files.stop_failing();
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  EXPECT_EQ(events_in(dir.path() / folder / "events.jsonl").size(), 2u);
}

TEST(DiskErrorsVanished, AFolderRemovedUnderTheLogIsMadeAgain) {
  TempDir dir;
  IncidentLog log(config_in(dir.path()));
  const std::string folder = begin_now(log);
  log.event("alarm", json::object());
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  std::filesystem::remove_all(dir.path() / folder);
  log.event("aim", {{"after", "removal"}});
  const auto path = dir.path() / folder / "events.jsonl";
  ASSERT_TRUE(wait_until(
      [&] { return std::filesystem::exists(path) && !of_kind(events_in(path), "aim").empty(); }));
  EXPECT_GE(log.status().write_errors, 1u);
  EXPECT_NE(log.status().last_error.find("removed"), std::string::npos) << log.status().last_error;
  for (const json& event : events_in(path)) EXPECT_TRUE(event.contains("seq"));
}

TEST(DiskErrorsBacklog, WhenTheBacklogIsFullLinesAreDroppedAndNoted) {
  TempDir dir;
  FakeRecordFiles files;
  IncidentLogSizes sizes;
  sizes.backlog_bytes = 2000;
  IncidentLog log(config_in(dir.path()), files, sizes);
  files.fail(FileOp::write, ENOSPC, "events.jsonl");
  const std::string folder = begin_now(log);
  for (int index = 0; index < 100; ++index) log.event("aim", {{"n", index}});
  ASSERT_TRUE(wait_until([&] { return log.status().events_dropped > 0; }));
  files.stop_failing();
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  log.event("flame_out", json::object());  // a line after the drops carries the note
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  const auto events = events_in(dir.path() / folder / "events.jsonl");
  expect_consecutive(events);
  const std::size_t kept = of_kind(events, "aim").size();
  const auto notes = of_kind(events, "records_dropped");
  ASSERT_FALSE(notes.empty());
  std::uint64_t noted = 0;
  for (const json& note : notes) noted += note["events"].get<std::uint64_t>();
  EXPECT_EQ(kept + noted, 100u);
  EXPECT_EQ(noted, log.status().events_dropped);
  int previous = -1;
  for (const json& aim : of_kind(events, "aim")) {  // in order, none twice
    EXPECT_GT(aim["n"].get<int>(), previous);
    previous = aim["n"].get<int>();
  }
}

TEST(DiskErrorsStuck, CallsNeverBlockWhileTheWriterIsStuck) {
  TempDir dir;
  FakeRecordFiles files;
  IncidentLog log(config_in(dir.path()), files);
  files.block(FileOp::write, "events.jsonl");
  const std::string folder = begin_now(log);
  ASSERT_TRUE(files.wait_until_blocked());
  auto calls = std::async(std::launch::async, [&] {
    int accepted = 0;
    for (int index = 0; index < 10000; ++index) {
      if (log.event("detection", {{"n", index}})) ++accepted;
    }
    return accepted;
  });
  const bool returned = calls.wait_for(5s) == std::future_status::ready;
  if (!returned) files.release();  // let the test end either way
  ASSERT_TRUE(returned) << "event() blocked behind a stuck write";
  const int accepted = calls.get();
  const IncidentLogStatus stuck = log.status();
  EXPECT_GT(stuck.events_dropped, 0u);
  EXPECT_EQ(static_cast<std::uint64_t>(accepted) + stuck.events_dropped, 10000u);

  files.release();
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  const auto events = events_in(dir.path() / folder / "events.jsonl");
  expect_consecutive(events);
  EXPECT_EQ(of_kind(events, "detection").size(), static_cast<std::size_t>(accepted));
}

}  // namespace
}  // namespace firetrack::app::records
