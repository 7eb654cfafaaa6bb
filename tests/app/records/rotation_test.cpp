// Rotation: the oldest incident folders go beyond max_incidents or
// max_total_mb, oldest by incident number; never the current incident,
// never a folder that is not an incident's.

#include <gtest/gtest.h>

#include <chrono>
#include <opencv2/core.hpp>

#include "firetrack/app/records/incident_log.hpp"
#include "test_support.hpp"

namespace firetrack::app::records {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::begin_now;
using testing::config_in;
using testing::TempDir;
using testing::wait_until;
namespace fs = std::filesystem;

// An old incident's folder holding `bytes` of events.
fs::path old_incident(const fs::path& directory, const std::string& name, std::size_t bytes) {
  fs::create_directories(directory / name);
  testing::write_text(directory / name / "events.jsonl", std::string(bytes, 'x'));
  return directory / name;
}

TEST(Rotation, BeyondMaxIncidentsTheOldestGo) {
  TempDir dir;
  std::vector<fs::path> old;
  for (int number = 1; number <= 5; ++number) {
    old.push_back(old_incident(
        dir.path(),
        "2026-01-0" + std::to_string(number) + "T00-00-00Z-000" + std::to_string(number), 100));
  }
  RecordsConfig config = config_in(dir.path());
  config.max_incidents = 3;
  IncidentLog log(config);
  const std::string current = begin_now(log);
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  EXPECT_FALSE(fs::exists(old[0]));
  EXPECT_FALSE(fs::exists(old[1]));
  EXPECT_FALSE(fs::exists(old[2]));
  EXPECT_TRUE(fs::exists(old[3]));
  EXPECT_TRUE(fs::exists(old[4]));
  EXPECT_TRUE(fs::exists(dir.path() / current));
}

TEST(Rotation, BeyondMaxTotalMbTheOldestGo) {
  TempDir dir;
  const std::size_t mib = 1024 * 1024;
  const fs::path first = old_incident(dir.path(), "2026-01-01T00-00-00Z-0001", mib);
  const fs::path second = old_incident(dir.path(), "2026-01-02T00-00-00Z-0002", mib);
  const fs::path third = old_incident(dir.path(), "2026-01-03T00-00-00Z-0003", mib);
  RecordsConfig config = config_in(dir.path());
  config.max_total_mb = 2.5;
  IncidentLog log(config);
  begin_now(log);
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  EXPECT_FALSE(fs::exists(first));
  EXPECT_TRUE(fs::exists(second));
  EXPECT_TRUE(fs::exists(third));
}

TEST(Rotation, OldestMeansLowestNumberNotEarliestName) {
  TempDir dir;
  // A clock set to 1970 at boot named the newer incident.
  const fs::path newer = old_incident(dir.path(), "1970-01-01T00-00-10Z-0009", 10);
  const fs::path older = old_incident(dir.path(), "2026-01-01T00-00-00Z-0003", 10);
  RecordsConfig config = config_in(dir.path());
  config.max_incidents = 2;
  IncidentLog log(config);
  const std::string current = begin_now(log);
  EXPECT_NE(current.find("-0010"), std::string::npos);
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  EXPECT_FALSE(fs::exists(older));
  EXPECT_TRUE(fs::exists(newer));
}

TEST(Rotation, TheCurrentIncidentStaysEvenOverTheLimits) {
  TempDir dir;
  const fs::path other = old_incident(dir.path(), "2026-01-01T00-00-00Z-0001", 10);
  const fs::path not_an_incident = dir.path() / "lost+found";
  fs::create_directories(not_an_incident);
  testing::write_text(not_an_incident / "big", std::string(100'000, 'x'));
  RecordsConfig config = config_in(dir.path());
  config.max_incidents = 1;
  config.max_total_mb = 0.01;  // 10 kB: less than one snapshot
  IncidentLog log(config);
  const std::string current = begin_now(log);
  for (int index = 0; index < 200; ++index) {
    log.event("aim", {{"n", index}, {"padding", std::string(100, 'p')}});
  }
  cv::Mat frame(480, 640, CV_8UC3);
  cv::randu(frame, cv::Scalar::all(0), cv::Scalar::all(255));  // noise: a large JPEG
  EXPECT_TRUE(log.snapshot(frame, {}, "over the limit"));
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  EXPECT_FALSE(fs::exists(other));
  EXPECT_TRUE(fs::exists(not_an_incident / "big"));
  const auto events = testing::events_in(dir.path() / current / "events.jsonl");
  EXPECT_EQ(testing::of_kind(events, "aim").size(), 200u);  // events are always kept
  const IncidentLogStatus status = log.status();
  EXPECT_EQ(status.snapshots_written, 0u);  // no room for it
  EXPECT_EQ(status.snapshots_dropped, 1u);
  EXPECT_NE(status.last_error.find("max_total_mb"), std::string::npos) << status.last_error;
}

TEST(Rotation, AnEndedIncidentIsRotatedOutOnlyWhenALaterOneBegins) {
  TempDir dir;
  RecordsConfig config = config_in(dir.path());
  config.max_incidents = 1;
  IncidentLog log(config);
  const std::string first = begin_now(log);
  log.end_incident({{"result", "out"}});
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  EXPECT_TRUE(fs::exists(dir.path() / first / "summary.json"));
  const std::string second = begin_now(log);
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  EXPECT_FALSE(fs::exists(dir.path() / first));
  EXPECT_TRUE(fs::exists(dir.path() / second / "events.jsonl"));
}

}  // namespace
}  // namespace firetrack::app::records
