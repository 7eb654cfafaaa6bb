// The set-point handshake and halt as pure logic: statuswords in,
// controlword bits and targets out.

#include "firetrack/drivers/cia402/profile_position.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firetrack/drivers/cia402/power_state.hpp"

namespace {

using namespace firetrack::drivers::cia402;
using namespace std::chrono_literals;
using firetrack::hal::Timestamp;

constexpr std::uint16_t kEnabled = 0x0237;
constexpr std::uint16_t kAck = statusword::kSetpointAcknowledge;
constexpr std::uint16_t kReached = statusword::kTargetReached;

class Cia402ProfilePosition : public ::testing::Test {
 protected:
  ProfilePositionMotion motion{100ms};
  Timestamp now{};

  void move(std::int32_t target, std::uint32_t speed, std::int32_t actual = 0) {
    motion.command({MotionRequest::Kind::move, target, speed}, actual);
  }
  std::optional<std::string> update(std::uint16_t statusword) {
    now += 10ms;
    return motion.update(statusword, now);
  }
};

TEST_F(Cia402ProfilePosition, HandshakeRaisesNewSetpointUntilAcknowledged) {
  motion.hold(0);
  EXPECT_EQ(motion.controlword_bits() & controlword::kNewSetpoint, 0);
  move(5000, 200);
  EXPECT_FALSE(update(kEnabled));
  EXPECT_TRUE(motion.controlword_bits() & controlword::kNewSetpoint);
  EXPECT_TRUE(motion.controlword_bits() & controlword::kChangeSetImmediately);
  EXPECT_EQ(motion.target_counts(), 5000);
  ASSERT_TRUE(motion.requesting());
  EXPECT_EQ(motion.requesting()->velocity_counts_per_s, 200u);
  // Acknowledged: bit 4 goes down, the handshake waits for bit 12 to fall.
  EXPECT_FALSE(update(kEnabled | kAck));
  EXPECT_EQ(motion.controlword_bits() & controlword::kNewSetpoint, 0);
  EXPECT_FALSE(motion.requesting());
  EXPECT_FALSE(motion.settled(kEnabled | kAck | kReached, 5000, 10, true));
  EXPECT_FALSE(update(kEnabled));
  EXPECT_FALSE(motion.settled(kEnabled, 2500, 10, true));
  EXPECT_TRUE(motion.settled(kEnabled | kReached, 4995, 10, true));
  EXPECT_FALSE(motion.settled(kEnabled | kReached, 4900, 10, true));
  EXPECT_FALSE(motion.settled(kEnabled | kReached, 4995, 10, false));
}

TEST_F(Cia402ProfilePosition, ANewTargetWaitsForTheHandshakeToBeFree) {
  motion.hold(0);
  move(5000, 200);
  update(kEnabled);
  move(8000, 200);
  // Still the first set-point's handshake.
  EXPECT_EQ(motion.target_counts(), 5000);
  update(kEnabled | kAck);
  update(kEnabled);
  EXPECT_TRUE(motion.controlword_bits() & controlword::kNewSetpoint);
  EXPECT_EQ(motion.target_counts(), 8000);
  EXPECT_EQ(motion.move_target(), 8000);
}

TEST_F(Cia402ProfilePosition, TheSameMoveAgainChangesNothing) {
  motion.hold(0);
  move(5000, 200);
  update(kEnabled);
  update(kEnabled | kAck);
  update(kEnabled);
  move(5000, 200);
  update(kEnabled);
  EXPECT_FALSE(motion.requesting());
  move(5000, 300);  // a new speed is a new set-point
  update(kEnabled);
  EXPECT_TRUE(motion.requesting());
}

TEST_F(Cia402ProfilePosition, UnacknowledgedSetpointTimesOut) {
  motion.hold(0);
  move(5000, 200);
  std::optional<std::string> error;
  for (int i = 0; i < 20 && !error; ++i) error = update(kEnabled);
  ASSERT_TRUE(error);
  EXPECT_THAT(*error, testing::HasSubstr("did not acknowledge a new set-point within 100 ms"));
  EXPECT_THAT(*error, testing::HasSubstr("0x0237"));
}

TEST_F(Cia402ProfilePosition, HaltSetsBit8AndSettlesAtStandstill) {
  motion.hold(0);
  move(5000, 200);
  update(kEnabled);
  update(kEnabled | kAck);
  motion.command({MotionRequest::Kind::halt, 0, 0}, 1200);
  update(kEnabled);
  EXPECT_TRUE(motion.controlword_bits() & controlword::kHalt);
  EXPECT_FALSE(motion.move_target());
  EXPECT_FALSE(motion.settled(kEnabled, 1300, 10, true));
  EXPECT_TRUE(motion.settled(kEnabled | kReached, 1300, 10, true));
  // A move clears the halt.
  move(0, 200, 1300);
  update(kEnabled);
  EXPECT_EQ(motion.controlword_bits() & controlword::kHalt, 0);
  EXPECT_TRUE(motion.requesting());
}

TEST_F(Cia402ProfilePosition, HoldForgetsTheHandshake) {
  motion.hold(0);
  move(5000, 200);
  update(kEnabled);
  motion.hold(42);
  EXPECT_EQ(motion.target_counts(), 42);
  EXPECT_FALSE(motion.requesting());
  EXPECT_EQ(motion.controlword_bits() & controlword::kNewSetpoint, 0);
  EXPECT_TRUE(motion.settled(kEnabled | kReached, 42, 10, true));
}

}  // namespace
