// The records' small parts: folder names, event lines, reading an events
// file back, the lock-free queue.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <vector>

#include "bounded_queue.hpp"
#include "event_line.hpp"
#include "firetrack/app/records/event_reader.hpp"
#include "firetrack/app/records/snapshot_schedule.hpp"
#include "record_names.hpp"
#include "test_support.hpp"

namespace firetrack::app::records {
namespace {

using namespace std::chrono_literals;
using detail::BoundedQueue;
using nlohmann::json;

std::chrono::system_clock::time_point utc(long long seconds_since_epoch, int milliseconds = 0) {
  return std::chrono::system_clock::time_point(std::chrono::seconds(seconds_since_epoch) +
                                               std::chrono::milliseconds(milliseconds));
}

TEST(RecordNames, FolderNamesCarryTheUtcTimeAndTheNumber) {
  // 2026-12-14T20:31:05Z
  EXPECT_EQ(detail::incident_folder_name(utc(1797280265), 7), "2026-12-14T20-31-05Z-0007");
  EXPECT_EQ(detail::incident_folder_name(utc(0), 123456), "1970-01-01T00-00-00Z-123456");
}

TEST(RecordNames, FolderNamesSortByTime) {
  std::vector<std::string> names = {detail::incident_folder_name(utc(1797280265), 3),
                                    detail::incident_folder_name(utc(1797280264), 9),
                                    detail::incident_folder_name(utc(1797366665), 1)};
  std::vector<std::string> sorted = names;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<std::string>{names[1], names[0], names[2]}));
}

TEST(RecordNames, TheNumberIsReadBackOnlyFromAnIncidentFolderName) {
  EXPECT_EQ(detail::incident_number("2026-12-14T20-31-05Z-0007"), 7u);
  EXPECT_EQ(detail::incident_number("2026-12-14T20-31-05Z-12345"), 12345u);
  EXPECT_FALSE(detail::incident_number("lost+found"));
  EXPECT_FALSE(detail::incident_number("2026-12-14T20-31-05Z-"));
  EXPECT_FALSE(detail::incident_number("2026-12-14T20-31-05Z-00x7"));
  EXPECT_FALSE(detail::incident_number("2026-12-14T20:31:05Z-0007"));
}

TEST(RecordNames, WallTimesAreIso8601UtcWithMilliseconds) {
  EXPECT_EQ(detail::iso8601_utc_ms(utc(1797280265, 42)), "2026-12-14T20:31:05.042Z");
  EXPECT_EQ(detail::snapshot_file_name(3, "jpg"), "snapshot-0003.jpg");
}

TEST(EventLine, LeadsWithSeqTimesAndKindThenTheFields) {
  const RecordTime at{hal::Timestamp(std::chrono::microseconds(12'345'678'901)),
                      utc(1797280265, 123)};
  const std::string line =
      detail::event_line(4, at, "aim", {{"azimuth_deg", 12.5}, {"elevation_deg", 40}});
  ASSERT_FALSE(line.empty());
  EXPECT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n'), line.size() - 1);
  EXPECT_EQ(line.rfind(R"({"seq":4,"t_mono_s":12345.678901,"t_wall":"2026-12-14T20:31:05.123Z",)"
                       R"("kind":"aim",)",
                       0),
            0u)
      << line;
  const json parsed = json::parse(line);
  EXPECT_EQ(parsed["azimuth_deg"], 12.5);
  EXPECT_EQ(parsed["elevation_deg"], 40);
}

TEST(EventLine, FieldsCannotOverwriteTheLeadingKeys) {
  const json parsed = json::parse(detail::event_line(
      1, RecordTime{}, "fault", {{"seq", 99}, {"kind", "other"}, {"reason", "estop"}}));
  EXPECT_EQ(parsed["seq"], 1);
  EXPECT_EQ(parsed["kind"], "fault");
  EXPECT_EQ(parsed["reason"], "estop");
}

TEST(EventLine, NonObjectFieldsGoUnderValue) {
  EXPECT_EQ(json::parse(detail::event_line(0, RecordTime{}, "note", 42))["value"], 42);
  EXPECT_FALSE(json::parse(detail::event_line(0, RecordTime{}, "note", nullptr)).contains("value"));
}

TEST(EventLine, TextThatIsNotUtf8IsReplacedNotThrown) {
  std::string line;
  EXPECT_NO_THROW(line = detail::event_line(0, RecordTime{}, "bad\xff", {{"text", "x\xfe\n"}}));
  const json parsed = json::parse(line);
  EXPECT_EQ(parsed["kind"].get<std::string>().substr(0, 3), "bad");
  EXPECT_EQ(line.find('\n'), line.size() - 1);  // the field's newline is escaped
}

TEST(ReadEvents, AFinalLineWithoutNewlineIsDiscarded) {
  testing::TempDir dir;
  const auto path = dir.path() / "events.jsonl";
  testing::write_text(path, "{\"seq\":0}\n{\"seq\":1}\n{\"seq\":2,\"ki");
  const EventsRead read = read_events(path);
  EXPECT_TRUE(read.error.empty());
  EXPECT_EQ(read.lines, (std::vector<std::string>{"{\"seq\":0}", "{\"seq\":1}"}));
  EXPECT_TRUE(read.torn_tail_discarded);
  EXPECT_EQ(read.torn_tail_bytes, 12u);
}

TEST(ReadEvents, AWholeFileKeepsEveryLine) {
  testing::TempDir dir;
  const auto path = dir.path() / "events.jsonl";
  testing::write_text(path, "{}\n{}\n");
  const EventsRead read = read_events(path);
  EXPECT_EQ(read.lines.size(), 2u);
  EXPECT_FALSE(read.torn_tail_discarded);
  testing::write_text(path, "");
  EXPECT_TRUE(read_events(path).lines.empty());
}

TEST(ReadEvents, AMissingFileIsAnErrorNotAThrow) {
  const EventsRead read = read_events("/nonexistent/events.jsonl");
  EXPECT_FALSE(read.error.empty());
  EXPECT_TRUE(read.lines.empty());
}

TEST(BoundedQueue, KeepsOrderAndRefusesWhenFull) {
  BoundedQueue<int> queue(4);
  EXPECT_EQ(queue.capacity(), 4u);
  for (int value = 0; value < 4; ++value) {
    int item = value;
    EXPECT_TRUE(queue.try_push(item));
  }
  int extra = 9;
  EXPECT_FALSE(queue.try_push(extra));
  EXPECT_EQ(extra, 9);  // a refused item stays with the caller
  for (int value = 0; value < 4; ++value) {
    int item = -1;
    ASSERT_TRUE(queue.try_pop(item));
    EXPECT_EQ(item, value);
  }
  int item = -1;
  EXPECT_FALSE(queue.try_pop(item));
}

TEST(BoundedQueue, KeepFreeLeavesRoomForOthers) {
  BoundedQueue<int> queue(8);
  int item = 0;
  int pushed = 0;
  while (queue.try_push(item, 3)) ++pushed;
  EXPECT_EQ(pushed, 5);
  EXPECT_TRUE(queue.try_push(item, 0));
  EXPECT_TRUE(queue.try_push(item, 0));
  EXPECT_TRUE(queue.try_push(item, 0));
  EXPECT_FALSE(queue.try_push(item, 0));
}

TEST(BoundedQueue, ProducersOnSeveralThreadsLoseNothing) {
  BoundedQueue<int> queue(64);
  constexpr int kPerProducer = 20000;
  std::atomic<int> refused{0};
  std::vector<std::thread> producers;
  for (int producer = 0; producer < 3; ++producer) {
    producers.emplace_back([&, producer] {
      for (int index = 0; index < kPerProducer; ++index) {
        int item = producer * kPerProducer + index;
        while (!queue.try_push(item)) {
          refused.fetch_add(1);
          std::this_thread::yield();
        }
      }
    });
  }
  std::set<int> seen;
  std::vector<int> last_of(3, -1);
  while (seen.size() < 3u * kPerProducer) {
    int item = -1;
    if (!queue.try_pop(item)) {
      std::this_thread::yield();
      continue;
    }
    EXPECT_TRUE(seen.insert(item).second);
    const int producer = item / kPerProducer;
    EXPECT_GT(item, last_of[producer]);  // each producer's items in its order
    last_of[producer] = item;
  }
  for (std::thread& producer : producers) producer.join();
  EXPECT_EQ(seen.size(), 3u * kPerProducer);
}

TEST(SnapshotSchedule, DueAtTheStartOfSprayingThenEveryPeriod) {
  SnapshotSchedule schedule(5.0);
  const hal::Timestamp start(std::chrono::seconds(100));
  EXPECT_FALSE(schedule.due(start, false));
  EXPECT_TRUE(schedule.due(start, true));
  EXPECT_FALSE(schedule.due(start + 4s, true));
  EXPECT_TRUE(schedule.due(start + 5s, true));
  EXPECT_FALSE(schedule.due(start + 6s, false));
  EXPECT_TRUE(schedule.due(start + 7s, true));  // a new spell starts with one
}

}  // namespace
}  // namespace firetrack::app::records
