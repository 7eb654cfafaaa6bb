// The transition log keeps the newest kCapacity transitions, numbered since
// start, so that a controller running for years stays bounded and readers
// following it by number keep their place.

#include "firetrack/control/transition_log.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace firetrack::control {
namespace {

TransitionRecord numbered(std::size_t number) {
  return {hal::Timestamp{}, SupervisorState::idle, SupervisorState::scan,
          TransitionReason::alarm_raised, std::to_string(number)};
}

TEST(TransitionLog, KeepsTheNewestAndNumbersThemSinceStart) {
  TransitionLog log;
  EXPECT_TRUE(log.empty());
  const std::size_t pushed = TransitionLog::kCapacity + 10;
  for (std::size_t number = 0; number < pushed; ++number) log.push(numbered(number));
  EXPECT_EQ(log.size(), pushed);
  EXPECT_EQ(log.first(), 10u);
  EXPECT_EQ(static_cast<std::size_t>(log.end() - log.begin()), TransitionLog::kCapacity);
  EXPECT_EQ(log[10].detail, "10");
  EXPECT_EQ(log[pushed - 1].detail, std::to_string(pushed - 1));
  EXPECT_EQ(log.back().detail, std::to_string(pushed - 1));
  EXPECT_EQ(log.begin()->detail, "10");
}

TEST(TransitionLog, AReaderFollowingByNumberSeesEveryOneOnce) {
  TransitionLog log;
  std::vector<std::string> seen;
  std::size_t next = 0;
  // Three at a time, read after each, far past the capacity.
  for (std::size_t number = 0; number < 3 * TransitionLog::kCapacity; ++number) {
    log.push(numbered(number));
    if (number % 3 != 2) continue;
    for (; next < log.size(); ++next) seen.push_back(log[next].detail);
  }
  ASSERT_EQ(seen.size(), 3 * TransitionLog::kCapacity);
  for (std::size_t number = 0; number < seen.size(); ++number) {
    ASSERT_EQ(seen[number], std::to_string(number));
  }
}

}  // namespace
}  // namespace firetrack::control
