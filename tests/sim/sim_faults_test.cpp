// Faults started and ended now (SimWorld::inject, clear) rather than at a
// scenario's time, and the two the matrix added: frames arriving corrupted
// and the fire-alarm line chattering.

#include <gtest/gtest.h>

#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/sim_world.hpp"
#include "sim_test_world.hpp"

namespace firetrack::sim {
namespace {

geometry::RobotGeometry robot() { return sim_test::roof_robot(); }

ScenarioFault fault_of(FaultKind kind) {
  ScenarioFault fault;
  fault.kind = kind;
  return fault;
}

TEST(SimFaults, AnInjectedFaultActsFromNowUntilCleared) {
  SimWorld world(Scenario{}, robot(), SimWiring{});
  world.advance_to(1.0);
  EXPECT_TRUE(world.devices().estop.read().high);  // a healthy chain reads high
  world.inject(fault_of(FaultKind::estop));
  world.advance_to(1.01);
  EXPECT_FALSE(world.devices().estop.read().high);
  ASSERT_EQ(world.faults().size(), 1u);
  EXPECT_EQ(world.faults()[0].kind, FaultKind::estop);
  EXPECT_NEAR(world.faults()[0].at_s, 1.0, 0.003);  // at the next device step
  EXPECT_FALSE(world.faults()[0].end_s);
  world.clear(FaultKind::estop);
  world.advance_to(1.02);
  EXPECT_TRUE(world.devices().estop.read().high);
  ASSERT_TRUE(world.faults()[0].end_s);
  EXPECT_NEAR(*world.faults()[0].end_s, 1.01, 1e-9);
}

TEST(SimFaults, AClearedJamThatNeverMetAMoveNeverTakesEffect) {
  SimWorld world(Scenario{}, robot(), SimWiring{});
  world.inject(fault_of(FaultKind::filter_stuck));
  world.advance_to(0.5);
  world.clear(FaultKind::filter_stuck);
  world.devices().filter.request(hal::FilterPosition::ir_in);
  world.advance_to(1.0);
  EXPECT_TRUE(world.faults().empty());
  EXPECT_EQ(world.devices().filter.status().position, hal::FilterPosition::ir_in);
}

TEST(SimFaults, AJamMidTravelLeavesTheFilterBetweenPositions) {
  SimWorld world(Scenario{}, robot(), SimWiring{});
  world.devices().filter.request(hal::FilterPosition::ir_in);
  world.advance_to(0.1);
  ASSERT_EQ(world.devices().filter.status().position, hal::FilterPosition::moving);
  world.inject(fault_of(FaultKind::filter_stuck));
  world.advance_to(2.0);
  EXPECT_EQ(world.devices().filter.status().position, hal::FilterPosition::moving);
  ASSERT_EQ(world.faults().size(), 1u);
  EXPECT_NEAR(world.faults()[0].at_s, 0.1, 0.003);
}

// Each of a scenario's alarms raises the line from its at_s to its clear_s.
TEST(SimFaults, TheAlarmLineFollowsEveryAlarmOfTheScenario) {
  Scenario scenario;
  scenario.duration_s = 100.0;
  scenario.alarms = {{1.0, 2.0}, {5.0, 6.0}, {9.0, std::nullopt}};
  SimWorld world(scenario, robot(), SimWiring{});
  const std::vector<std::pair<double, bool>> expected{{0.5, false}, {1.5, true},  {3.0, false},
                                                      {5.5, true},  {7.0, false}, {9.5, true},
                                                      {50.0, true}};
  for (const auto& [t_s, raised] : expected) {
    world.advance_to(t_s);
    EXPECT_EQ(world.devices().fire_alarm.read().high, raised) << "at " << t_s << " s";
  }
}

// Chatter flips the line to the other level and back every toggle_s, from
// the injection; cleared, the line shows the panel's true level again.
TEST(SimFaults, AlarmChatterTogglesTheLineEveryToggleTime) {
  Scenario scenario;
  scenario.alarms = {{0.5, std::nullopt}};
  SimWorld world(scenario, robot(), SimWiring{});
  world.advance_to(1.0);
  ASSERT_TRUE(world.devices().fire_alarm.read().high);
  ScenarioFault chatter = fault_of(FaultKind::alarm_chatter);
  chatter.toggle_s = 0.05;
  world.inject(chatter);
  std::vector<bool> levels;
  for (int step = 1; step <= 8; ++step) {
    world.advance_to(1.0 + 0.05 * step - 0.025);
    levels.push_back(world.devices().fire_alarm.read().high);
  }
  EXPECT_EQ(levels, (std::vector<bool>{false, true, false, true, false, true, false, true}));
  world.clear(FaultKind::alarm_chatter);
  world.advance_to(world.now_s() + 0.2);
  EXPECT_TRUE(world.devices().fire_alarm.read().high);
}

// Corrupted frames arrive at the camera's rate, each wrong in the next of
// five ways: torn, another size, a short stride, no pixels, a format that
// does not fit the buffer.
TEST(SimFaults, CorruptedFramesArriveWrongInEveryWayInTurn) {
  SimWorld world(Scenario{}, robot(), SimWiring{});
  hal::Camera& camera = world.devices().camera;
  hal::Frame frame;
  ASSERT_EQ(camera.wait_for_frame(hal::from_seconds(0.1), frame), hal::CameraResult::frame);
  const int width = frame.width_px;
  const int height = frame.height_px;
  const int stride = frame.stride_bytes;
  const hal::PixelFormat format = frame.format;
  world.inject(fault_of(FaultKind::frames_corrupted));
  std::set<std::string> ways;
  for (int index = 0; index < 10; ++index) {
    ASSERT_EQ(camera.wait_for_frame(hal::from_seconds(0.1), frame), hal::CameraResult::frame);
    if (!frame.data) {
      ways.insert("no pixels");
    } else if (frame.width_px != width || frame.height_px != height) {
      ways.insert(frame.width_px == width / 2 ? "other size" : "wrong format");
    } else if (frame.stride_bytes < stride) {
      ways.insert("short stride");
    } else if (frame.format != format) {
      ways.insert("wrong format");  // a grey buffer called BGR
    } else {
      // Torn: the lower rows a constant filler.
      const std::uint8_t* last_row = frame.data + static_cast<std::ptrdiff_t>(height - 1) * stride;
      EXPECT_EQ(std::count(last_row, last_row + width, last_row[0]), width);
      ways.insert("torn");
    }
  }
  EXPECT_EQ(ways.size(), 5u) << ::testing::PrintToString(ways);
  world.clear(FaultKind::frames_corrupted);
  world.advance_to(world.now_s() + 0.1);
  ASSERT_EQ(camera.wait_for_frame(hal::from_seconds(0.1), frame), hal::CameraResult::frame);
  EXPECT_EQ(frame.width_px, width);
  EXPECT_EQ(frame.stride_bytes, stride);
}

// The output faults as they happen (issue 20.2): the world, not the fault,
// decides what the line does.
Scenario instant_supply() {
  Scenario scenario;
  scenario.supply.pump_run_up_s = 0.0;
  scenario.supply.valve_stroke_s = 0.0;
  scenario.supply.flow_switch_delay_s = 0.0;
  return scenario;
}

ScenarioFault output_failure(const char* output) {
  ScenarioFault fault = fault_of(FaultKind::output_failed);
  fault.output = output;
  return fault;
}

// A failed driver refuses the writes and its line keeps the level it had,
// for every output: the pump runs on, a relay keeps signalling.
TEST(SimFaults, AFailedOutputKeepsItsLineWhereItWas) {
  SimWorld world(instant_supply(), robot(), SimWiring{});
  hal::Devices& devices = world.devices();
  ASSERT_TRUE(devices.pump.write(true));
  ASSERT_TRUE(devices.valve.write(true));
  ASSERT_TRUE(devices.spraying_relay.write(true));
  world.advance_to(0.5);
  ASSERT_TRUE(world.water().flowing);
  for (const char* output :
       {"valve", "pump", "fire_confirmed_relay", "spraying_relay", "fault_relay"}) {
    world.inject(output_failure(output));
  }
  world.advance_to(0.51);
  EXPECT_FALSE(devices.valve.write(false));
  EXPECT_FALSE(devices.pump.write(false));
  EXPECT_FALSE(devices.fire_confirmed_relay.write(true));
  EXPECT_FALSE(devices.spraying_relay.write(false));
  EXPECT_FALSE(devices.fault_relay.write(false));  // energised: healthy, as wired by default
  world.advance_to(1.0);
  EXPECT_TRUE(world.water().valve_open);
  EXPECT_TRUE(world.water().pump_on);
  EXPECT_TRUE(world.water().flowing);
  EXPECT_FALSE(world.relays().fire_confirmed);
  EXPECT_TRUE(world.relays().spraying);
  EXPECT_TRUE(world.relays().fault);  // never written: de-energised, signalling a fault
  world.clear(FaultKind::output_failed);
  world.advance_to(1.01);
  EXPECT_TRUE(devices.valve.write(false));
  EXPECT_TRUE(devices.pump.write(false));
  world.advance_to(1.1);
  EXPECT_FALSE(world.water().flowing);
}

// A valve stuck open passes water while the pump runs, and with a standing
// pressure in the supply even once it has stopped; stuck shut, it lets none
// through. The writes succeed either way.
TEST(SimFaults, AStuckValveStaysWhereItWasWhateverItsLineDoes) {
  Scenario scenario = instant_supply();
  scenario.supply.standing_pressure = 0.25;
  SimWorld world(scenario, robot(), SimWiring{});
  hal::Devices& devices = world.devices();
  ASSERT_TRUE(devices.pump.write(true));
  ASSERT_TRUE(devices.valve.write(true));
  world.advance_to(0.5);
  world.inject(fault_of(FaultKind::valve_stuck));
  world.advance_to(0.51);
  EXPECT_TRUE(devices.valve.write(false));
  EXPECT_TRUE(devices.pump.write(false));
  world.advance_to(1.5);
  EXPECT_FALSE(world.water().valve_open);  // the line
  EXPECT_FALSE(world.water().pump_on);
  EXPECT_EQ(world.water().valve_opening, 1.0);
  EXPECT_TRUE(world.water().flowing);
  EXPECT_NEAR(world.water().flow_fraction, 0.5, 0.05);  // the square root of the standing share
  EXPECT_TRUE(world.water().flow_switch);
  world.clear(FaultKind::valve_stuck);
  world.advance_to(1.6);
  EXPECT_EQ(world.water().valve_opening, 0.0);
  EXPECT_FALSE(world.water().flowing);

  // Stuck shut: opened, no water comes.
  world.inject(fault_of(FaultKind::valve_stuck));
  world.advance_to(1.61);
  EXPECT_TRUE(devices.pump.write(true));
  EXPECT_TRUE(devices.valve.write(true));
  world.advance_to(2.5);
  EXPECT_TRUE(world.water().valve_open);
  EXPECT_EQ(world.water().valve_opening, 0.0);
  EXPECT_FALSE(world.water().flowing);
}

// A driver stuck energised opens the valve whatever is written, and says
// every write succeeded. Without a standing pressure, the pump stopped,
// no water flows.
TEST(SimFaults, AValveStuckEnergisedOpensWhateverIsWritten) {
  for (const double standing : {0.0, 0.25}) {
    Scenario scenario = instant_supply();
    scenario.supply.standing_pressure = standing;
    SimWorld world(scenario, robot(), SimWiring{});
    hal::Devices& devices = world.devices();
    world.advance_to(0.2);
    ASSERT_FALSE(world.water().valve_open);
    world.inject(fault_of(FaultKind::valve_stuck_energised));
    world.advance_to(0.21);
    EXPECT_TRUE(devices.valve.write(false));
    EXPECT_TRUE(devices.pump.write(false));
    world.advance_to(0.5);
    EXPECT_TRUE(world.water().valve_open) << standing;
    EXPECT_EQ(world.water().valve_opening, 1.0) << standing;
    EXPECT_EQ(world.water().flowing, standing > 0.0) << standing;
    world.clear(FaultKind::valve_stuck_energised);
    EXPECT_TRUE(devices.valve.write(false));
    world.advance_to(0.6);
    EXPECT_FALSE(world.water().valve_open) << standing;
    EXPECT_FALSE(world.water().flowing) << standing;
  }
}

}  // namespace
}  // namespace firetrack::sim
