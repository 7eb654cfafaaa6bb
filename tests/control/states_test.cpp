// Each supervisor state alone, over a mission context and plain fake
// devices: no simulator, no Controller cycle. And the state machine's door:
// a transition the table lacks is refused, counted and leaves no trace.

#include "firetrack/control/states.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fake_devices.hpp"
#include "firetrack/app/config/config.hpp"
#include "firetrack/app/wiring/geometry_model.hpp"
#include "firetrack/control/state_machine.hpp"

namespace firetrack::control {
namespace {

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

using namespace fakes;

ScanPlan plan_for(const ControlConfig& config, const ControlModel& model) {
  auto plan =
      plan_scan(model.localiser, model.aim_solver.limits(), config.scan, config.frame_rate_hz);
  if (!plan) throw std::runtime_error(plan.error());
  return *plan;
}

class States : public ::testing::Test {
 protected:
  States()
      : config_(app::load_config(kSource / "config" / "sim.toml")),
        geometry_(config_),
        model_{geometry_.localiser, geometry_.aim_solver, geometry_.jet},
        plan_(plan_for(config_.control, model_)) {
    // The water-off reference on (config/sim.toml has it off): the valve
    // waits for its frames.
    config_.control.reference.frames = 5;
  }

  MissionContext& mission() {
    if (!mission_) {
      mission_.emplace(config_.control, model_, robot_.devices, plan_);
      read_devices();
    }
    return *mission_;
  }
  // What the Controller's cycle does before a state steps.
  void read_devices() {
    MissionContext& m = *mission_;
    m.read.azimuth = robot_.azimuth.status();
    m.read.elevation = robot_.elevation.status();
    m.read.filter = robot_.filter.status();
    m.status.joints = {m.read.azimuth.position_deg, m.read.elevation.position_deg};
  }
  // One cycle's frame (an empty scene), the devices read and the filter's
  // move marked done once it is where it was asked to be, as the
  // Controller's cycle does.
  Cycle cycle(std::span<const ActiveFault> faults = {}) {
    robot_.camera.wait_for_frame(hal::from_seconds(0.06), frame_);
    read_devices();
    MissionContext& m = *mission_;
    if (m.read.filter.position == m.read.filter.requested) m.filter_move.requested_at.reset();
    return Cycle{robot_.clock.now(), &frame_, faults};
  }
  // A fire known to the mission, at a reachable place.
  std::size_t known_fire(const Eigen::Vector2d& ground_m) {
    KnownFire fire;
    fire.ground_m = ground_m;
    fire.confirmed_at = robot_.clock.now();
    mission().fires.push_back(fire);
    return mission().fires.size() - 1;
  }
  // Compensate on aim: the valve opens after the wait for the water-off
  // frames (none come here: max_wait_s).
  void open_on_aim(CompensateState& compensate) {
    MissionContext& m = *mission_;
    ASSERT_FALSE(compensate.step(m, Cycle{robot_.clock.now(), nullptr, {}}).has_value());
    robot_.clock.advance(config_.control.reference.max_wait_s + 0.01);
    ASSERT_FALSE(compensate.step(m, Cycle{robot_.clock.now(), nullptr, {}}).has_value());
    ASSERT_TRUE(m.status.valve_open);
  }
  template <typename Expected>
  static void expect_next(const std::optional<Next>& next, TransitionReason reason) {
    ASSERT_TRUE(next.has_value());
    EXPECT_TRUE(std::holds_alternative<Expected>(next->to))
        << "to " << name(id_of(next->to)) << ", expected " << name(Expected::kId);
    EXPECT_EQ(next->reason, reason) << name(next->reason);
  }

  app::FiretrackConfig config_;
  app::GeometryModel geometry_;
  ControlModel model_;
  ScanPlan plan_;
  FakeRobot robot_;
  hal::Frame frame_;
  std::optional<MissionContext> mission_;
};

TEST_F(States, IdleStartsAScanOnTheAlarmButNotAgainUntilItHasBeenReleased) {
  MissionContext& m = mission();
  IdleState idle;
  idle.enter(m, robot_.clock.now());
  EXPECT_FALSE(idle.step(m, cycle()).has_value());
  m.status.alarm = true;
  expect_next<ScanState>(idle.step(m, cycle()), TransitionReason::alarm_raised);

  // Every fire out with after_fires_out = idle: the same alarm must not
  // start another incident.
  IdleState done(true);
  done.enter(m, robot_.clock.now());
  EXPECT_FALSE(done.step(m, cycle()).has_value());
  m.status.alarm = false;
  EXPECT_FALSE(done.step(m, cycle()).has_value());
  m.status.alarm = true;
  expect_next<ScanState>(done.step(m, cycle()), TransitionReason::alarm_raised);
}

TEST_F(States, IdleEntersTheSafeState) {
  MissionContext& m = mission();
  m.status.valve_open = true;
  m.status.pump_on = true;
  m.status.target_m = Eigen::Vector2d(3.0, 4.0);
  IdleState().enter(m, robot_.clock.now());
  EXPECT_FALSE(m.status.valve_open);
  EXPECT_FALSE(m.status.pump_on);
  EXPECT_FALSE(m.status.target_m);
  EXPECT_FALSE(robot_.valve.high) << "written at once, not at the end of the cycle";
  EXPECT_GT(robot_.azimuth.halts, 0);
}

TEST_F(States, ANewIncidentsScanForgetsTheLastOnesFiresAndStartsOnTheFirstRing) {
  MissionContext& m = mission();
  known_fire({10.0, 10.0});
  m.ignored.add({20.0, 0.0}, hal::Timestamp::max());
  m.scan.turn = 1;
  ScanState scan(ScanState::Start::new_incident);
  scan.enter(m, robot_.clock.now());
  EXPECT_TRUE(m.fires.empty());
  EXPECT_FALSE(m.ignored_at({20.0, 0.0}, robot_.clock.now()));
  EXPECT_EQ(m.scan.turn, 0U);
  EXPECT_DOUBLE_EQ(robot_.azimuth.status().target_deg, m.command.theta1_deg);
  EXPECT_DOUBLE_EQ(robot_.elevation.status().target_deg, plan_.ring_in_turn(0).theta2_joint_deg);
}

TEST_F(States, ScanResumedAfterACandidateKeepsItsRing) {
  MissionContext& m = mission();
  ASSERT_GT(plan_.rings.size(), 1U);
  known_fire({10.0, 10.0});
  m.scan.turn = 1;
  ScanState scan(ScanState::Start::resume);
  scan.enter(m, robot_.clock.now());
  EXPECT_EQ(m.scan.turn, 1U);
  EXPECT_EQ(m.fires.size(), 1U);
  EXPECT_DOUBLE_EQ(robot_.elevation.status().target_deg, plan_.ring_in_turn(1).theta2_joint_deg);
}

// The order of the rings, and each ring whole (turns = after_dwell): the
// sweep starts where joint 1 is, goes to the ring's nearer end, back over
// the whole ring to its far end, and only then on to the next ring. The
// fake axes reach each target at once, so every cycle moves the scan on by
// one command.
class ScanOrderTest : public States, public ::testing::WithParamInterface<ScanOrder> {};

TEST_P(ScanOrderTest, EachRingIsSweptWholeInTheConfiguredOrder) {
  config_.control.scan.order = GetParam();
  config_.control.scan.turns = ScanTurns::after_dwell;
  plan_ = plan_for(config_.control, model_);
  ASSERT_GT(plan_.rings.size(), 1U);
  robot_.azimuth.reaches_target = robot_.elevation.reaches_target = true;
  robot_.azimuth.move_to(20.0, 30.0);  // parked part way round the sector
  MissionContext& m = mission();
  ScanState scan(ScanState::Start::new_incident);
  scan.enter(m, robot_.clock.now());
  // The commands as (elevation, azimuth), each change once.
  std::vector<std::pair<double, double>> commands;
  const auto record = [&] {
    const std::pair<double, double> now{robot_.elevation.status().target_deg,
                                        robot_.azimuth.status().target_deg};
    if (commands.empty() || commands.back() != now) commands.push_back(now);
  };
  record();
  for (int cycles = 0; cycles < 12; ++cycles) {
    ASSERT_FALSE(scan.step(m, cycle()).has_value());
    record();
  }
  const ScanRing& first =
      GetParam() == ScanOrder::outer_first ? plan_.rings.back() : plan_.rings.front();
  const ScanRing& second =
      plan_.rings[GetParam() == ScanOrder::outer_first ? plan_.rings.size() - 2 : 1];
  ASSERT_GE(commands.size(), 5U);
  EXPECT_EQ(commands[0], std::make_pair(first.theta2_joint_deg, 20.0));
  // 20 degrees is nearer the sector's maximum.
  EXPECT_EQ(commands[1], std::make_pair(first.theta2_joint_deg, first.sweep_max_deg));
  EXPECT_EQ(commands[2], std::make_pair(first.theta2_joint_deg, first.sweep_min_deg))
      << "the first ring swept back whole before the next";
  EXPECT_EQ(commands[3], std::make_pair(second.theta2_joint_deg,
                                        std::clamp(first.sweep_min_deg, second.sweep_min_deg,
                                                   second.sweep_max_deg)));
  EXPECT_EQ(commands[4], std::make_pair(second.theta2_joint_deg, second.sweep_max_deg));
}

// Started at a ring's end, the sweep goes to the other end: the whole ring
// in its turn, not a sweep of nothing and on to the next ring.
TEST_P(ScanOrderTest, StartedAtAnEndTheRingIsSweptToTheOther) {
  config_.control.scan.order = GetParam();
  config_.control.scan.turns = ScanTurns::after_dwell;
  plan_ = plan_for(config_.control, model_);
  const ScanRing& first = plan_.ring_in_turn(0);
  robot_.azimuth.reaches_target = robot_.elevation.reaches_target = true;
  robot_.azimuth.move_to(first.sweep_max_deg, 30.0);
  MissionContext& m = mission();
  ScanState scan(ScanState::Start::new_incident);
  scan.enter(m, robot_.clock.now());
  ASSERT_FALSE(scan.step(m, cycle()).has_value());
  EXPECT_DOUBLE_EQ(robot_.elevation.status().target_deg, first.theta2_joint_deg);
  EXPECT_DOUBLE_EQ(robot_.azimuth.status().target_deg, first.sweep_min_deg);
}

INSTANTIATE_TEST_SUITE_P(Orders, ScanOrderTest,
                         ::testing::Values(ScanOrder::outer_first, ScanOrder::inner_first),
                         [](const ::testing::TestParamInfo<ScanOrder>& info) {
                           return std::string(info.param == ScanOrder::outer_first ? "outer_first"
                                                                                   : "inner_first");
                         });

// The paper's sweep (turns = at_sector_ends): from where joint 1 is to the
// sector's nearer end, then straight on to the next ring.
TEST_F(States, AtSectorEndsTheFirstRingStartedPartWayIsLeftForTheNextRound) {
  config_.control.scan.turns = ScanTurns::at_sector_ends;
  plan_ = plan_for(config_.control, model_);
  ASSERT_GT(plan_.rings.size(), 1U);
  robot_.azimuth.reaches_target = robot_.elevation.reaches_target = true;
  robot_.azimuth.move_to(20.0, 30.0);
  MissionContext& m = mission();
  ScanState scan(ScanState::Start::new_incident);
  scan.enter(m, robot_.clock.now());
  for (int cycles = 0; cycles < 2; ++cycles) ASSERT_FALSE(scan.step(m, cycle()).has_value());
  EXPECT_DOUBLE_EQ(robot_.azimuth.status().target_deg, plan_.azimuth_max_deg);
  ASSERT_FALSE(scan.step(m, cycle()).has_value());
  EXPECT_DOUBLE_EQ(robot_.elevation.status().target_deg, plan_.ring_in_turn(1).theta2_joint_deg);
}

TEST_F(States, AScanAfterAFireIsOutShowsNoFireAndNoLanding) {
  MissionContext& m = mission();
  m.target_fire = known_fire({20.0, 20.0});
  m.status.target_m = Eigen::Vector2d(20.0, 20.0);
  m.status.landing_m = Eigen::Vector2d(20.3, 19.8);
  m.status.landing_error_m = 0.36;
  ScanState scan(ScanState::Start::after_fire_out);
  scan.enter(m, robot_.clock.now());
  EXPECT_FALSE(m.status.target_m);
  EXPECT_FALSE(m.status.landing_m);
  EXPECT_FALSE(m.status.landing_error_m);
  EXPECT_EQ(m.fires.size(), 1U);  // the fire is remembered, only not being dealt with
}

TEST_F(States, LocateLooksStraightAtTheCandidateAndRejectsOneThatNeverConfirms) {
  config_.control.locate.stop_first = true;
  robot_.azimuth.reaches_target = robot_.elevation.reaches_target = true;
  MissionContext& m = mission();
  const Eigen::Vector2d candidate(20.0, 5.0);
  LocateState locate(candidate);
  locate.enter(m, robot_.clock.now());
  EXPECT_GT(robot_.azimuth.halts, 0) << "the scan stops";
  EXPECT_FALSE(locate.step(m, cycle()).has_value());
  const geometry::JointAngles view = m.view_command(candidate);
  EXPECT_NEAR(robot_.azimuth.status().target_deg, view.theta1_deg, 1e-9);
  EXPECT_NEAR(robot_.elevation.status().target_deg, view.theta2_deg, 1e-9);
  // An empty scene: nothing confirms within max_confirm_frames usable
  // frames (after the filter's settle time).
  std::optional<Next> next;
  int cycles = 0;
  while (!next && cycles++ < 200) next = locate.step(m, cycle());
  expect_next<ScanState>(next, TransitionReason::candidate_rejected);
  EXPECT_GE(cycles, config_.control.locate.max_confirm_frames);
  EXPECT_TRUE(m.ignored_at(candidate, robot_.clock.now()));
  EXPECT_TRUE(m.ignored_at(candidate + Eigen::Vector2d(1.0, 0.0), robot_.clock.now()));
  robot_.clock.advance(config_.control.locate.retry_rejected_after_s + 1.0);
  EXPECT_FALSE(m.ignored_at(candidate, robot_.clock.now())) << "tried again after a while";
}

TEST_F(States, LocateWithoutStoppingFirstTurnsStraightToTheView) {
  config_.control.locate.stop_first = false;
  MissionContext& m = mission();
  const Eigen::Vector2d candidate(20.0, 5.0);
  LocateState locate(candidate);
  locate.enter(m, robot_.clock.now());
  EXPECT_EQ(robot_.azimuth.halts, 0) << "no stop between the sweep and the view";
  const geometry::JointAngles view = m.view_command(candidate);
  EXPECT_NEAR(robot_.azimuth.status().target_deg, view.theta1_deg, 1e-9);
  EXPECT_NEAR(robot_.elevation.status().target_deg, view.theta2_deg, 1e-9);
}

TEST_F(States, CompensateAimsOpensTheWaterOnAimAndMovesOnWhenTheFlowIsConfirmed) {
  MissionContext& m = mission();
  const std::size_t fire = known_fire({20.0, 20.0});
  CompensateState compensate(fire);
  compensate.enter(m, robot_.clock.now());
  const geometry::AimSolution aim = model_.aim_solver.aim({20.0, 20.0}, 0.0);
  EXPECT_NEAR(m.command.theta1_deg, aim.command.theta1_deg, 1e-9);
  EXPECT_NEAR(m.command.theta2_deg, aim.command.theta2_deg, 1e-9);
  EXPECT_EQ(robot_.filter.status().requested, hal::FilterPosition::visible);
  // The fake axes stay where they are: not on aim, no water.
  EXPECT_FALSE(compensate.step(m, cycle()).has_value());
  EXPECT_FALSE(m.status.valve_open) << "not on aim yet";
  m.read.azimuth.position_deg = m.command.theta1_deg;
  m.read.elevation.position_deg = m.command.theta2_deg;
  EXPECT_FALSE(compensate.step(m, Cycle{robot_.clock.now(), nullptr, {}}).has_value());
  // On aim, the valve waits for the water-off reference's frames of the
  // still view ([vision.reference]); none come here, so at most max_wait_s.
  EXPECT_FALSE(m.status.valve_open) << "opened without waiting for the water-off frames";
  robot_.clock.advance(0.5 * config_.control.reference.max_wait_s);
  EXPECT_FALSE(compensate.step(m, Cycle{robot_.clock.now(), nullptr, {}}).has_value());
  EXPECT_FALSE(m.status.valve_open);
  robot_.clock.advance(0.5 * config_.control.reference.max_wait_s + 0.01);
  const Cycle on_aim{robot_.clock.now(), nullptr, {}};
  EXPECT_FALSE(compensate.step(m, on_aim).has_value());
  EXPECT_TRUE(m.status.valve_open);
  EXPECT_EQ(m.status.landing_evidence.openings_without_reference, 1U);
  EXPECT_FALSE(compensate.step(m, on_aim).has_value()) << "no flow yet";
  m.status.water_flow = true;
  expect_next<SprayTrackState>(compensate.step(m, on_aim), TransitionReason::water_confirmed);
  EXPECT_TRUE(m.water.confirmed);
  EXPECT_TRUE(m.fires[fire].water_at.has_value());
}

// An area fire's water steps over its spray pattern; seen wider during an
// IR check, the pattern widens and goes on from another point: the aim
// moves there with it, so the water lands as far from the new point as it
// did from the old one, and the steps after start where the water is.
TEST_F(States, AFireSeenWiderMovesTheAimToTheWidenedPatternsPoint) {
  MissionContext& m = mission();
  const Eigen::Vector2d fire_m(30.0, 6.0);
  const std::size_t fire = known_fire(fire_m);
  m.fires[fire].base_width_m = 3.0;
  CompensateState compensate(fire);
  compensate.enter(m, robot_.clock.now());
  m.predict_jet(m.command, true);
  m.aim_tracker.start(m.command, robot_.clock.now());
  ASSERT_TRUE(m.jet.landing_m.has_value());
  // The loop's landing on the fire starts the pattern at its first point.
  ASSERT_TRUE(m.step_spray_pattern(robot_.clock.now(), fire_m));
  ASSERT_TRUE(m.spray_pattern.active());
  const Eigen::Vector2d point_before_m = m.water_target_m();
  const Eigen::Vector2d miss_before_m = *m.jet.landing_m - point_before_m;
  const geometry::JointAngles tracked_before = m.aim_tracker.command();

  m.saw_fire_width(m.fires[fire], 6.0, robot_.clock.now());
  const Eigen::Vector2d point_after_m = m.water_target_m();
  ASSERT_GT((point_after_m - point_before_m).norm(), 0.5)
      << "the widened pattern's point is elsewhere, or this test proves nothing";
  ASSERT_TRUE(m.jet.landing_m.has_value());
  const Eigen::Vector2d miss_after_m = *m.jet.landing_m - point_after_m;
  EXPECT_LT((miss_after_m - miss_before_m).norm(), 0.15)
      << "the water would land " << (miss_after_m - miss_before_m).norm()
      << " m farther from the widened pattern's point than it did from the old one";
  EXPECT_GT(std::abs(m.aim_tracker.command().theta1_deg - tracked_before.theta1_deg) +
                std::abs(m.aim_tracker.command().theta2_deg - tracked_before.theta2_deg),
            0.0);
  EXPECT_NEAR(m.aim_tracker.command().theta1_deg, m.command.theta1_deg, 1e-9);
  EXPECT_NEAR(m.aim_tracker.command().theta2_deg, m.command.theta2_deg, 1e-9)
      << "the loop goes on from the aim the water is at";
}

// Back from verify a moment after the valve closed, the flow switch still
// shows the last water (its release delay; the valve was still stroking
// shut): that reading does not confirm the new opening, which would then
// look like water lost when the switch releases. Its drop and return does,
// or its lasting stale_flow_s.
TEST_F(States, CompensateTakesNoFlowLeftFromTheLastOpeningForThisOnesWater) {
  for (const bool drops : {true, false}) {
    mission_.reset();
    MissionContext& m = mission();
    CompensateState compensate(known_fire({20.0, 20.0}));
    compensate.enter(m, robot_.clock.now());
    m.read.azimuth.position_deg = m.command.theta1_deg;
    m.read.elevation.position_deg = m.command.theta2_deg;
    m.status.water_flow = true;  // the last water, still shown
    open_on_aim(compensate);
    robot_.clock.advance(0.2);
    EXPECT_FALSE(compensate.step(m, Cycle{robot_.clock.now(), nullptr, {}}).has_value())
        << "the stale reading confirmed the water";
    EXPECT_FALSE(m.water.confirmed);
    if (drops) {
      m.status.water_flow = false;  // the switch releases ...
      robot_.clock.advance(0.5);
      EXPECT_FALSE(compensate.step(m, Cycle{robot_.clock.now(), nullptr, {}}).has_value());
      m.status.water_flow = true;  // ... and closes on the new water
    } else {
      robot_.clock.advance(config_.control.compensate.stale_flow_s);
    }
    expect_next<SprayTrackState>(compensate.step(m, Cycle{robot_.clock.now(), nullptr, {}}),
                                 TransitionReason::water_confirmed);
  }
}

TEST_F(States, CompensateFaultsWhenTheFlowSwitchNeverConfirms) {
  MissionContext& m = mission();
  CompensateState compensate(known_fire({20.0, 20.0}));
  compensate.enter(m, robot_.clock.now());
  m.read.azimuth.position_deg = m.command.theta1_deg;
  m.read.elevation.position_deg = m.command.theta2_deg;
  open_on_aim(compensate);
  robot_.clock.advance(config_.control.compensate.flow_confirm_timeout_s + 0.1);
  expect_next<FaultState>(compensate.step(m, Cycle{robot_.clock.now(), nullptr, {}}),
                          TransitionReason::no_water_flow);
}

TEST_F(States, SoakKeepsTheWaterForItsTimeThenVerifies) {
  MissionContext& m = mission();
  m.target_fire = known_fire({20.0, 20.0});
  SoakState soak;
  soak.enter(m, robot_.clock.now());
  EXPECT_FALSE(soak.step(m, cycle()).has_value());
  robot_.clock.advance(config_.control.soak.soak_s);
  expect_next<VerifyState>(soak.step(m, cycle()), TransitionReason::soak_complete);
}

TEST_F(States, VerifyClosesTheWaterAndFindsTheFireOutAfterItsTime) {
  MissionContext& m = mission();
  m.target_fire = known_fire({20.0, 20.0});
  m.status.valve_open = true;
  VerifyState verify;
  verify.enter(m, robot_.clock.now());
  EXPECT_FALSE(m.status.valve_open);
  EXPECT_FALSE(verify.step(m, cycle()).has_value());
  robot_.clock.advance(config_.control.soak.verify_s);
  expect_next<ScanState>(verify.step(m, cycle()), TransitionReason::fire_out);
  EXPECT_TRUE(m.fires[m.target_fire].out);
}

TEST_F(States, FaultKeepsWaterOnlyWhereConfiguredAndOnlyWhileItFlowed) {
  config_.control.faults.safe_state[TransitionReason::camera_stall] = SafeState::keep_water;
  MissionContext& m = mission();
  m.status.alarm = true;
  m.status.valve_open = true;
  m.water.confirmed = true;
  FaultState kept(TransitionReason::camera_stall);
  kept.enter(m, robot_.clock.now());
  EXPECT_TRUE(m.status.valve_open);
  EXPECT_TRUE(m.status.water_kept_in_fault);
  EXPECT_EQ(m.status.fault, TransitionReason::camera_stall);
  // An e-stop beside it closes the kept water.
  const ActiveFault both[] = {{TransitionReason::camera_stall, {}}, {TransitionReason::estop, {}}};
  EXPECT_FALSE(kept.step(m, cycle(both)).has_value());
  EXPECT_FALSE(m.status.valve_open);
  EXPECT_FALSE(m.status.water_kept_in_fault);

  m.status.valve_open = true;
  m.water.confirmed = true;
  FaultState stopped(TransitionReason::estop);
  stopped.enter(m, robot_.clock.now());
  EXPECT_FALSE(m.status.valve_open);
  EXPECT_FALSE(m.status.water_kept_in_fault);
}

TEST_F(States, FaultLeavesOnlyOnAResetWithEveryCauseGone) {
  MissionContext& m = mission();
  FaultState fault(TransitionReason::estop);
  fault.enter(m, robot_.clock.now());
  const ActiveFault estop[] = {{TransitionReason::estop, "e-stop input asserted"}};
  m.requests.reset = true;
  EXPECT_FALSE(fault.step(m, cycle(estop)).has_value()) << "the e-stop is still pressed";
  m.requests.reset = false;
  EXPECT_FALSE(fault.step(m, cycle()).has_value()) << "released, but nobody reset";
  m.requests.reset = true;
  expect_next<IdleState>(fault.step(m, cycle()), TransitionReason::reset);
  EXPECT_FALSE(m.status.fault.has_value());
}

TEST_F(States, MaintenanceEndsWhenNoLongerRequestedAndLeavingItAbortsTheTestShots) {
  config_.control.test_shots.enabled = true;
  config_.control.test_shots.azimuths_deg = {10.0};
  config_.control.test_shots.elevations_deg = {40.0};
  MissionContext& m = mission();
  m.requests.maintenance = true;
  MaintenanceState maintenance;
  maintenance.enter(m, robot_.clock.now());
  m.requests.test_shots = true;
  EXPECT_FALSE(maintenance.step(m, cycle()).has_value());
  ASSERT_EQ(m.test_run.phase, TestShotPhase::running);
  maintenance.exit(m, TransitionReason::estop, "e-stop input asserted");
  EXPECT_EQ(m.test_run.phase, TestShotPhase::aborted);
  EXPECT_EQ(m.test_run.abort_reason, "estop: e-stop input asserted");
  EXPECT_FALSE(m.status.valve_open);

  m.requests = {};
  expect_next<IdleState>(maintenance.step(m, cycle()), TransitionReason::maintenance_ended);
}

TEST_F(States, TheMachineCarriesOutATransitionInTheTable) {
  MissionContext& m = mission();
  StateMachine machine;
  m.status.alarm = true;
  EXPECT_TRUE(machine.transition(
      m, {ScanState(ScanState::Start::new_incident), TransitionReason::alarm_raised, {}}));
  EXPECT_EQ(machine.id(), SupervisorState::scan);
  EXPECT_EQ(m.status.state, SupervisorState::scan);
  ASSERT_EQ(machine.log().size(), 1U);
  EXPECT_EQ(machine.log().back().reason, TransitionReason::alarm_raised);
  EXPECT_EQ(m.status.illegal_transitions, 0U);
}

TEST_F(States, TheMachineRefusesCountsAndNamesATransitionTheTableLacks) {
  MissionContext& m = mission();
  known_fire({20.0, 20.0});
  StateMachine machine;
  // Idle cannot go to compensate, and compensate's enter() would aim and
  // ask for the visible filter: refused, none of that happens.
  EXPECT_FALSE(machine.transition(m, {CompensateState(0), TransitionReason::fire_confirmed, {}}));
  EXPECT_EQ(machine.id(), SupervisorState::idle);
  EXPECT_EQ(m.status.state, SupervisorState::idle);
  EXPECT_EQ(machine.log().size(), 0U);
  EXPECT_EQ(m.status.illegal_transitions, 1U);
  EXPECT_EQ(m.status.last_illegal_transition, "idle -> compensate (fire_confirmed)");
  EXPECT_NE(robot_.filter.status().requested, hal::FilterPosition::visible);
  EXPECT_FALSE(m.status.target_m.has_value());
  // A legal row with the wrong reason is refused too.
  EXPECT_FALSE(machine.transition(
      m, {ScanState(ScanState::Start::new_incident), TransitionReason::fire_out, {}}));
  EXPECT_EQ(m.status.illegal_transitions, 2U);
}

}  // namespace
}  // namespace firetrack::control
