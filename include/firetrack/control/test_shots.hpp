#pragma once
// What a test-shot sequence (maintenance mode, [control.test_shots]) has
// done so far: the shots fired, where each one's water settled, and how the
// run ended. The app writes the shots file for fit-compensation from it.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "firetrack/geometry/kinematics.hpp"
#include "firetrack/hal/clock.hpp"

namespace firetrack::control {

enum class TestShotPhase {
  none,      // no sequence asked for since start
  running,   // shots being fired
  complete,  // every planned shot fired
  aborted,   // stopped early (see TestShotRun::abort_reason), or refused at the start
};

std::string_view name(TestShotPhase phase);

struct TestShotResult {
  geometry::JointAngles command;  // the joints' own angles, deg
  // The settled landing point on the ground; empty where the water never
  // settled in view within spray_s.
  std::optional<Eigen::Vector2d> landing_m;
  hal::Timestamp fired_at;  // when the water was confirmed
};

struct TestShotRun {
  std::uint32_t run = 0;  // 1 for the first sequence asked for since start
  TestShotPhase phase = TestShotPhase::none;
  std::size_t planned = 0;
  std::vector<TestShotResult> shots;  // fired so far, in order
  std::string abort_reason;
  bool aborted_by_alarm = false;  // the fire alarm stopped or refused it
};

}  // namespace firetrack::control
