// The Modbus driver's inner rules, each on its own: the register codec and
// scaling, when an axis counts as lost, the back-off, and what libmodbus's
// error numbers mean.

#include <gtest/gtest.h>
#include <modbus/modbus.h>

#include <cerrno>
#include <chrono>

#include "axis_health.hpp"
#include "backoff.hpp"
#include "modbus_link.hpp"
#include "register_codec.hpp"

namespace firetrack::drivers::modbus_detail {
namespace {

using std::chrono::milliseconds;

TEST(ModbusCodec, SplitsSigned32BitValuesInEitherWordOrder) {
  EXPECT_EQ(encode_int32(0x12345678, WordOrder::high_first),
            (std::array<std::uint16_t, 2>{0x1234, 0x5678}));
  EXPECT_EQ(encode_int32(0x12345678, WordOrder::low_first),
            (std::array<std::uint16_t, 2>{0x5678, 0x1234}));
  // -25500 is 0xFFFF9C64 in two's complement.
  EXPECT_EQ(encode_int32(-25500, WordOrder::high_first),
            (std::array<std::uint16_t, 2>{0xFFFF, 0x9C64}));
  EXPECT_EQ(encode_int32(-25500, WordOrder::low_first),
            (std::array<std::uint16_t, 2>{0x9C64, 0xFFFF}));
}

TEST(ModbusCodec, JoinsSigned32BitValuesInEitherWordOrder) {
  EXPECT_EQ(decode_int32(0xFFFF, 0x9C64, WordOrder::high_first), -25500);
  EXPECT_EQ(decode_int32(0x9C64, 0xFFFF, WordOrder::low_first), -25500);
  EXPECT_EQ(decode_int32(0x8000, 0x0000, WordOrder::high_first), -2147483647 - 1);
  EXPECT_EQ(decode_int32(0xFFFF, 0x7FFF, WordOrder::low_first), 2147483647);
  EXPECT_EQ(decode_int32(0x0001, 0x0000, WordOrder::high_first), 65536);
}

TEST(ModbusCodec, ScalesDegreesToCountsRoundedAndSaturated) {
  EXPECT_EQ(degrees_to_counts(12.3456, 1000.0), 12346);
  EXPECT_EQ(degrees_to_counts(-0.0004, 1000.0), 0);
  EXPECT_EQ(degrees_to_counts(1e12, 1000.0), 2147483647);
  EXPECT_EQ(degrees_to_counts(-1e12, 1000.0), -2147483647 - 1);
  EXPECT_DOUBLE_EQ(counts_to_degrees(-25500, 1000.0), -25.5);
}

TEST(ModbusCodec, ScalesSpeedToUnsignedUnitsOfTheRegisterWidth) {
  EXPECT_EQ(speed_to_units(-12.34, 10.0, 1), 123U);  // the sign is the target's business
  EXPECT_EQ(speed_to_units(1e6, 10.0, 1), 65535U);
  EXPECT_EQ(speed_to_units(1e6, 10.0, 2), 10000000U);
  EXPECT_EQ(encode_unsigned(70000, 1, WordOrder::high_first), (std::vector<std::uint16_t>{65535}));
  EXPECT_EQ(encode_unsigned(70000, 2, WordOrder::high_first),
            (std::vector<std::uint16_t>{0x0001, 0x1170}));
  EXPECT_EQ(encode_unsigned(70000, 2, WordOrder::low_first),
            (std::vector<std::uint16_t>{0x1170, 0x0001}));
}

TEST(ModbusCodec, ReadsStatusBitsByNumber) {
  EXPECT_TRUE(bit_set(0x8001, 0));
  EXPECT_TRUE(bit_set(0x8001, 15));
  EXPECT_FALSE(bit_set(0x8001, 1));
}

TEST(ModbusHealth, IsLostAtTheConfiguredCountOfFailedPollsAndNotBefore) {
  const hal::Timestamp start{};
  AxisHealth health(3, std::chrono::seconds(10), start);
  EXPECT_EQ(health.record_failure(start + milliseconds(1), "timeout"), AxisHealth::Change::none);
  EXPECT_EQ(health.record_failure(start + milliseconds(2), "timeout"), AxisHealth::Change::none);
  EXPECT_FALSE(health.lost());
  EXPECT_EQ(health.record_failure(start + milliseconds(3), "read: no answer"),
            AxisHealth::Change::lost);
  EXPECT_TRUE(health.lost());
  EXPECT_NE(health.reason().find("3 failed polls in a row"), std::string::npos) << health.reason();
  EXPECT_NE(health.reason().find("read: no answer"), std::string::npos) << health.reason();
}

TEST(ModbusHealth, AGoodPollInBetweenStartsTheCountAgain) {
  const hal::Timestamp start{};
  AxisHealth health(3, std::chrono::seconds(10), start);
  health.record_failure(start + milliseconds(1), "timeout");
  health.record_failure(start + milliseconds(2), "timeout");
  health.record_good(start + milliseconds(3));
  health.record_failure(start + milliseconds(4), "timeout");
  health.record_failure(start + milliseconds(5), "timeout");
  EXPECT_FALSE(health.lost());
}

TEST(ModbusHealth, IsLostWhenNoGoodAnswerCameWithinTheConfiguredTime) {
  const hal::Timestamp start{};
  AxisHealth health(1000, milliseconds(500), start);
  health.record_failure(start + milliseconds(100), "timeout");
  EXPECT_EQ(health.check(start + milliseconds(499)), AxisHealth::Change::none);
  EXPECT_EQ(health.check(start + milliseconds(500)), AxisHealth::Change::lost);
  EXPECT_NE(health.reason().find("no good answer for 0.50 s"), std::string::npos)
      << health.reason();
}

TEST(ModbusHealth, IsNotLostForMereQuietWithoutAFailure) {
  // A cycle that polled nothing (the drive waits its turn) is no evidence.
  const hal::Timestamp start{};
  AxisHealth health(3, milliseconds(500), start);
  EXPECT_EQ(health.check(start + std::chrono::seconds(5)), AxisHealth::Change::none);
  EXPECT_FALSE(health.lost());
}

TEST(ModbusHealth, RecoversOnTheNextGoodPoll) {
  const hal::Timestamp start{};
  AxisHealth health(1, std::chrono::seconds(10), start);
  health.record_failure(start + milliseconds(1), "timeout");
  ASSERT_TRUE(health.lost());
  EXPECT_EQ(health.record_good(start + milliseconds(2)), AxisHealth::Change::recovered);
  EXPECT_FALSE(health.lost());
  EXPECT_TRUE(health.reason().empty());
}

TEST(ModbusBackoff, DoublesUpToTheMaximumAndStartsOverOnReset) {
  Backoff backoff(milliseconds(100), milliseconds(350));
  EXPECT_EQ(backoff.next(), milliseconds(100));
  EXPECT_EQ(backoff.next(), milliseconds(200));
  EXPECT_EQ(backoff.next(), milliseconds(350));
  EXPECT_EQ(backoff.next(), milliseconds(350));
  backoff.reset();
  EXPECT_EQ(backoff.next(), milliseconds(100));
}

TEST(ModbusErrors, ClassifiesLibmodbusErrorNumbers) {
  EXPECT_EQ(classify_error(ETIMEDOUT), Failure::timeout);
  EXPECT_EQ(classify_error(EMBBADCRC), Failure::crc_error);
  EXPECT_EQ(classify_error(EMBXILFUN), Failure::exception);
  EXPECT_EQ(classify_error(EMBXGTAR), Failure::exception);
  EXPECT_EQ(classify_error(EMBBADDATA), Failure::invalid_answer);
  EXPECT_EQ(classify_error(EMBBADSLAVE), Failure::invalid_answer);
  EXPECT_EQ(classify_error(ECONNRESET), Failure::transport);
  EXPECT_EQ(classify_error(EIO), Failure::transport);
}

TEST(ModbusErrors, NamesExceptionCodes) {
  EXPECT_EQ(describe_exception(2), "exception 2 (illegal data address)");
  EXPECT_EQ(describe_exception(4), "exception 4 (slave device failure)");
  EXPECT_EQ(describe_exception(99), "exception 99 (unknown exception)");
}

}  // namespace
}  // namespace firetrack::drivers::modbus_detail
