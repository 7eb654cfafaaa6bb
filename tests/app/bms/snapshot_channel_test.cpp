// The publisher under a writer and readers at once: every read is one whole
// published value, never a mix of two, and values only move forward.

#include "firetrack/app/bms/snapshot_channel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "firetrack/app/bms/status_publisher.hpp"

namespace firetrack::app::bms {
namespace {

// Every field equal to the counter it was published with: a torn read
// shows as fields that differ.
struct Counters {
  std::uint64_t values[24] = {};
  std::uint16_t small = 0;  // a size that is not a whole number of words
};

TEST(SnapshotChannel, BeforeAnyPublishTheDefaultValue) {
  SnapshotChannel<Counters> channel;
  const Counters read = channel.latest();
  for (std::uint64_t value : read.values) EXPECT_EQ(value, 0U);
  EXPECT_EQ(channel.publications(), 0U);
  StatusPublisher status;
  EXPECT_FALSE(status.latest().published);
  EXPECT_EQ(status.latest().fire_x_cm, kAbsentInt16);  // T{}, not zeroed bytes
}

TEST(SnapshotChannel, ReturnsTheLastPublished) {
  SnapshotChannel<Counters> channel;
  Counters value;
  for (std::uint64_t round = 1; round <= 3; ++round) {
    for (auto& field : value.values) field = round;
    value.small = static_cast<std::uint16_t>(round);
    channel.publish(value);
  }
  const Counters read = channel.latest();
  EXPECT_EQ(read.values[0], 3U);
  EXPECT_EQ(read.values[23], 3U);
  EXPECT_EQ(read.small, 3U);
  EXPECT_EQ(channel.publications(), 3U);
}

TEST(SnapshotChannel, NoTornReadUnderConcurrentPublishAndRead) {
  SnapshotChannel<Counters> channel;
  constexpr std::uint64_t kPublishes = 200000;
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> torn{0};
  std::atomic<std::uint64_t> backwards{0};
  std::atomic<std::uint64_t> reads{0};
  auto reader = [&] {
    std::uint64_t last = 0;
    while (!done.load(std::memory_order_acquire)) {
      const Counters read = channel.latest();
      for (std::uint64_t value : read.values) {
        if (value != read.values[0]) ++torn;
      }
      if (read.small != static_cast<std::uint16_t>(read.values[0])) ++torn;
      if (read.values[0] < last) ++backwards;
      last = read.values[0];
      ++reads;
    }
  };
  std::vector<std::thread> readers;
  for (int index = 0; index < 2; ++index) readers.emplace_back(reader);
  Counters value;
  for (std::uint64_t counter = 1; counter <= kPublishes; ++counter) {
    for (auto& field : value.values) field = counter;
    value.small = static_cast<std::uint16_t>(counter);
    channel.publish(value);
  }
  // Let the readers see the final value at least once more.
  const std::uint64_t reads_at_end = reads.load();
  while (reads.load() < reads_at_end + 2) std::this_thread::yield();
  done.store(true, std::memory_order_release);
  for (auto& thread : readers) thread.join();
  EXPECT_EQ(torn.load(), 0U);
  EXPECT_EQ(backwards.load(), 0U);
  EXPECT_GT(reads.load(), 0U);
  EXPECT_EQ(channel.latest().values[0], kPublishes);
}

TEST(SnapshotChannel, StatusSnapshotIsNeverTorn) {
  StatusPublisher channel;
  StatusSnapshot snapshot;
  snapshot.fire_x_cm = 0;  // every checked field 0, as the counter
  channel.publish(snapshot);
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> torn{0};
  std::thread reader([&] {
    while (!done.load(std::memory_order_acquire)) {
      const StatusSnapshot read = channel.latest();
      const auto expected = static_cast<std::uint32_t>(read.heartbeat);
      if (read.uptime_s != expected || read.incidents != expected ||
          read.theta1_cdeg != static_cast<std::int32_t>(expected) ||
          read.fire_x_cm != static_cast<std::int16_t>(expected)) {
        ++torn;
      }
    }
  });
  for (std::uint32_t counter = 1; counter <= 100000; ++counter) {
    snapshot.heartbeat = counter;
    snapshot.uptime_s = counter;
    snapshot.incidents = counter;
    snapshot.theta1_cdeg = static_cast<std::int32_t>(counter);
    snapshot.fire_x_cm = static_cast<std::int16_t>(counter);
    channel.publish(snapshot);
  }
  done.store(true, std::memory_order_release);
  reader.join();
  EXPECT_EQ(torn.load(), 0U);
  EXPECT_EQ(channel.latest().heartbeat, 100000U);
}

}  // namespace
}  // namespace firetrack::app::bms
