// Linked into the test programs that drive the supervisor (the hil suites,
// the controller's own tests): a test during which any controller refused
// a transition its table lacks fails, whatever it asserted itself, so that
// a missing row shows as a red test rather than a robot stuck in a state.

#include <gtest/gtest.h>

#include <cstdint>

#include "firetrack/control/state_machine.hpp"

namespace {

class NoIllegalTransitions final : public ::testing::EmptyTestEventListener {
  void OnTestStart(const ::testing::TestInfo&) override {
    at_start_ = firetrack::control::illegal_transitions_in_process();
  }
  void OnTestEnd(const ::testing::TestInfo&) override {
    EXPECT_EQ(firetrack::control::illegal_transitions_in_process() - at_start_, 0U)
        << "the supervisor refused a transition its table lacks during this test "
           "(ControllerStatus::last_illegal_transition names it)";
  }
  std::uint64_t at_start_ = 0;
};

// Before main: gtest_main's RUN_ALL_TESTS sees the listener.
const bool kRegistered = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new NoIllegalTransitions);
  return true;
}();

}  // namespace
