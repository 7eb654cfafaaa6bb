// Commands from the server thread to the control thread: what take()
// returns, how requests merge, and the sequence numbers behind "pending"
// and "delivered".

#include "firetrack/app/bms/bms_commands.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace firetrack::app::bms {
namespace {

TEST(BmsCommands, NothingPendingAtFirst) {
  BmsCommands commands;
  EXPECT_FALSE(commands.take().any());
  EXPECT_EQ(commands.posted(), 0U);
  EXPECT_EQ(commands.delivered(), 0U);
}

TEST(BmsCommands, EachCommandArrivesOnce) {
  BmsCommands commands;
  EXPECT_EQ(commands.post(CommandCode::reset_fault), 1U);
  EXPECT_EQ(commands.post(CommandCode::acknowledge), 2U);
  const BmsRequests requests = commands.take();
  EXPECT_TRUE(requests.reset_fault);
  EXPECT_TRUE(requests.acknowledge);
  EXPECT_FALSE(requests.maintenance.has_value());
  EXPECT_EQ(commands.delivered(), 2U);
  EXPECT_FALSE(commands.take().any());  // taken, gone
  EXPECT_EQ(commands.delivered(), 2U);
}

TEST(BmsCommands, ALapseIsKnownForExactlyTheCommandAndSequenceThatLapsed) {
  BmsCommands commands;
  commands.post(CommandCode::reset_fault);
  commands.post(CommandCode::start_test_shots);
  const BmsRequests requests = commands.take();
  EXPECT_EQ(requests.sequence, 2U);
  EXPECT_FALSE(commands.lapsed(2, CommandCode::start_test_shots));
  commands.lapse(requests.sequence, CommandCode::start_test_shots);
  EXPECT_TRUE(commands.lapsed(2, CommandCode::start_test_shots));
  EXPECT_FALSE(commands.lapsed(2, CommandCode::reset_aim_map));
  EXPECT_FALSE(commands.lapsed(1, CommandCode::start_test_shots));
  // A later command is not the one that lapsed.
  commands.post(CommandCode::start_test_shots);
  EXPECT_FALSE(commands.lapsed(3, CommandCode::start_test_shots));
}

TEST(BmsCommands, TestShotsAndAimMapResetArriveAsTheirOwnRequests) {
  BmsCommands commands;
  commands.post(CommandCode::start_test_shots);
  BmsRequests requests = commands.take();
  EXPECT_TRUE(requests.start_test_shots);
  EXPECT_FALSE(requests.reset_aim_map);
  EXPECT_FALSE(requests.reset_fault);
  commands.post(CommandCode::reset_aim_map);
  commands.post(CommandCode::reset_aim_map);  // twice is one reset
  requests = commands.take();
  EXPECT_TRUE(requests.reset_aim_map);
  EXPECT_FALSE(requests.start_test_shots);
  EXPECT_EQ(commands.delivered(), 3U);
  EXPECT_FALSE(commands.take().any());
}

TEST(BmsCommands, MaintenanceTheLastOneWins) {
  BmsCommands commands;
  commands.post(CommandCode::maintenance_on);
  commands.post(CommandCode::maintenance_off);
  BmsRequests requests = commands.take();
  ASSERT_TRUE(requests.maintenance.has_value());
  EXPECT_FALSE(*requests.maintenance);
  commands.post(CommandCode::maintenance_off);
  commands.post(CommandCode::maintenance_on);
  requests = commands.take();
  ASSERT_TRUE(requests.maintenance.has_value());
  EXPECT_TRUE(*requests.maintenance);
  EXPECT_FALSE(requests.reset_fault);
}

TEST(BmsCommands, PendingUntilTaken) {
  BmsCommands commands;
  const std::uint64_t sequence = commands.post(CommandCode::reset_fault);
  EXPECT_EQ(commands.posted(), sequence);
  EXPECT_LT(commands.delivered(), sequence);
  commands.take();
  EXPECT_GE(commands.delivered(), sequence);
}

TEST(BmsCommands, ConcurrentPostAndTakeLoseNothing) {
  BmsCommands commands;
  constexpr int kPosts = 50000;
  std::atomic<bool> posting{true};
  int maintenance_seen = 0;
  std::thread poster([&] {
    for (int index = 0; index < kPosts; ++index) {
      commands.post(index % 2 == 0 ? CommandCode::reset_fault : CommandCode::maintenance_on);
    }
    posting.store(false);
  });
  int resets_seen = 0;
  while (posting.load()) {
    const BmsRequests requests = commands.take();
    if (requests.reset_fault) ++resets_seen;
    if (requests.maintenance) ++maintenance_seen;
  }
  poster.join();
  const BmsRequests last = commands.take();
  if (last.reset_fault) ++resets_seen;
  // Every sequence posted is delivered, and each kind arrived at least once.
  EXPECT_EQ(commands.delivered(), static_cast<std::uint64_t>(kPosts));
  EXPECT_GE(resets_seen, 1);
  EXPECT_GE(maintenance_seen + (last.maintenance ? 1 : 0), 1);
}

}  // namespace
}  // namespace firetrack::app::bms
