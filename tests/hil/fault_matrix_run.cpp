#include "fault_matrix_run.hpp"

#include <stdlib.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "fake_record_files.hpp"
#include "firetrack/app/bms/snapshot_fill.hpp"
#include "firetrack/app/daemon/daemon.hpp"
#include "firetrack/app/daemon/incident_event_feed.hpp"
#include "firetrack/app/records/event_reader.hpp"
#include "firetrack/app/wiring/device_factory.hpp"
#include "firetrack/app/wiring/geometry_model.hpp"
#include "firetrack/sim/sim_world.hpp"
#include "test_support.hpp"

namespace firetrack::hil {
namespace {

using control::SupervisorState;

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

// Limits of each phase, s of simulated time: generous, a cell that needs
// more has failed.
constexpr double kReachLimitS = 40.0;
constexpr double kFirstFaultLimitS = 5.0;
constexpr double kRecoverLimitS = 5.0;
constexpr double kWorksLimitS = 45.0;
// The hold: how long a fault lasts before it is cleared.
constexpr double kHoldS = 0.8;
constexpr double kKeptHoldS = kKeptWaterS + 0.7;
// Spraying, the filter is asked to move only at the next IR check
// (ir_check_period_s in the matrix, and a margin).
constexpr double kIrCheckWaitS = 2.2;
// The fault column: the second fault strikes this long after the first,
// once kept water is established.
constexpr double kSecondFaultAfterS = 0.25;
// A reset asked this long into the hold, while the cause lasts.
constexpr double kMidHoldResetS = 0.4;
// Disk cells: run on this long after the robot works again.
constexpr double kLingerS = 2.0;
constexpr double kDiskGiveUpS = 10.0;

// Maintenance cells: the alarm comes after the strike has been dealt with.
constexpr double kMaintenanceAlarmS = 3.0;
constexpr double kTestShotsAlarmS = 7.0;
constexpr double kTestShotRangeM = 20.0;
constexpr double kTestShotAzimuthDeg = 45.0;
// The flow switch's debounce (0.05 s) and a cycle or two: the test shot's
// water confirmed by then.
constexpr double kTestWaterConfirmedS = 0.2;

// What the script does to the records' disk; no-ops on a run without one.
struct DiskHooks {
  std::function<void()> fill = [] {};
  std::function<void()> free = [] {};
  std::function<bool()> failed_once = [] { return true; };
};

// The fault column's first fault.
sim::ScenarioFault first_fault_of(sim::FaultKind kind) {
  sim::ScenarioFault fault;
  fault.kind = kind;
  return fault;
}

// Where the robot cannot close the valve, the supply has a standing
// pressure (a mains): a valve left open lets water out with the pump off.
constexpr double kStandingPressure = 0.25;

bool water_on_a_fire(const sim::SimWorld& world) {
  const sim::WaterTruth& water = world.water();
  if (!water.landing) return false;
  for (const sim::FireTruth& fire : world.fires()) {
    if (fire.burning && (water.landing_m - fire.ground_m).norm() <= water.splash_radius_m) {
      return true;
    }
  }
  return false;
}

double hold_for(const Cell& cell) {
  double hold_s = cell.variant == Variant::keep_water ? kKeptHoldS : kHoldS;
  // A fault that shows only later (water that does not stop) is held as
  // much longer, so that its stillness bound, as late, ends inside the hold:
  // a nozzle moving when the fault came (verify's centred view) needs its
  // deceleration after it.
  hold_s += std::max(expected(cell).detect_within_s - kSafeWithinS, 0.0) + kLateBrakingS;
  if (cell.strike == Strike::filter_stuck && cell.where == Where::spray_track) {
    hold_s += kIrCheckWaitS;
  }
  return hold_s;
}

// The cell's procedure, one call after every cycle; the same on the plain
// loop and inside the daemon.
class CellScript {
 public:
  CellScript(const Cell& cell, DiskHooks disk)
      : cell_(cell), disk_(std::move(disk)), hold_s_(hold_for(cell)) {}

  void after_step(control::Controller& controller, sim::SimWorld& world) {
    const double now_s = world.now_s();
    switch (phase_) {
      case Phase::start:
        if (in_maintenance()) controller.request_maintenance(true);
        phase_ = Phase::reach;
        break;
      case Phase::reach:
        reach(controller, world, now_s);
        break;
      case Phase::first_fault:
        if (controller.state() == SupervisorState::fault && !run_.first_fault_s) {
          run_.first_fault_s = now_s;
        }
        if (run_.first_fault_s && now_s >= *run_.first_fault_s + kSecondFaultAfterS) {
          strike(controller, world);
        } else if (now_s > phase_since_s_ + kFirstFaultLimitS) {
          finish(controller, world);
        }
        break;
      case Phase::hold:
        hold(controller, world, now_s);
        break;
      case Phase::recover:
        recover(controller, now_s);
        break;
      case Phase::works:
        // Water released since recovering: not the tail of the kept water
        // still in the air.
        water_released_ |= world.water().valve_open;
        if (water_released_ && water_on_a_fire(world)) {
          run_.works_s = now_s;
          enter(Phase::linger, now_s);
        } else if (now_s > phase_since_s_ + kWorksLimitS) {
          finish(controller, world);
        }
        break;
      case Phase::linger:
        linger(controller, world, now_s);
        break;
      case Phase::done:
        break;
    }
  }

  bool done() const { return phase_ == Phase::done; }
  CellRun take() { return std::move(run_); }

 private:
  enum class Phase { start, reach, first_fault, hold, recover, works, linger, done };

  bool in_maintenance() const {
    return cell_.where == Where::maintenance || cell_.where == Where::test_shots;
  }

  void enter(Phase phase, double now_s) {
    phase_ = phase;
    phase_since_s_ = now_s;
  }

  void finish(const control::Controller& controller, const sim::SimWorld& world) {
    run_.transitions.assign(controller.transitions().begin(), controller.transitions().end());
    run_.test_shots = controller.test_shots();
    run_.end_s = world.now_s();
    phase_ = Phase::done;
  }

  // The world's test water has flowed for kTestWaterConfirmedS: long
  // enough for the controller to have confirmed it by its flow switch.
  bool test_water_established(const sim::SimWorld& world, double now_s) {
    if (!world.water().valve_open || !world.water().flowing) {
      test_water_since_s_.reset();
      return false;
    }
    if (!test_water_since_s_) test_water_since_s_ = now_s;
    return now_s >= *test_water_since_s_ + kTestWaterConfirmedS;
  }

  bool reached(const control::Controller& controller, sim::SimWorld& world, double now_s) {
    const SupervisorState state = controller.state();
    switch (cell_.where) {
      case Where::idle:
        // After the filter's first move (to IR, at start) has ended: a jam
        // mid-travel is another case (FaultMatrixEdges).
        return state == SupervisorState::idle && now_s >= 0.5;
      case Where::scan:
        return state == SupervisorState::scan;
      case Where::locate:
        return state == SupervisorState::locate;
      case Where::compensate:
        return state == SupervisorState::compensate;
      case Where::spray_track:
        return state == SupervisorState::spray_track;
      case Where::soak:
        return state == SupervisorState::soak;
      case Where::verify:
        return state == SupervisorState::verify;
      case Where::maintenance:
        return state == SupervisorState::maintenance && now_s >= 0.5;
      case Where::test_shots:
        return state == SupervisorState::maintenance &&
               controller.test_shots().phase == control::TestShotPhase::running &&
               test_water_established(world, now_s);
      case Where::fault: {
        if (state != SupervisorState::spray_track) return false;
        // The first fault is a jam of the filter at the first IR check
        // (fail-operational where configured); for a second jam, a camera
        // failure as soon as the water is on.
        if (cell_.strike == Strike::filter_stuck) return true;
        const hal::FilterStatus filter = world.devices().filter.status();
        return filter.requested != filter.position;
      }
    }
    return false;
  }

  void reach(control::Controller& controller, sim::SimWorld& world, double now_s) {
    if (cell_.where == Where::test_shots && controller.state() == SupervisorState::maintenance &&
        !test_shots_asked_) {
      controller.request_test_shots();
      test_shots_asked_ = true;
    }
    if (!reached(controller, world, now_s)) {
      if (now_s > kReachLimitS) finish(controller, world);
      return;
    }
    run_.reached = true;
    if (cell_.where == Where::fault) {
      first_fault_ = cell_.strike == Strike::filter_stuck ? sim::FaultKind::camera_failed
                                                          : sim::FaultKind::filter_stuck;
      world.inject(first_fault_of(*first_fault_));
      enter(Phase::first_fault, now_s);
      return;
    }
    strike(controller, world);
  }

  void strike(const control::Controller& controller, sim::SimWorld& world) {
    sample(controller, world);  // the state struck, as the hold's first sample
    run_.strike_s = world.now_s();
    run_.max_acceleration_dps2 = world.scenario().robot.max_acceleration_dps2;
    run_.water_at_strike = world.water().flowing;
    if (world_fault(cell_.strike)) {
      world.inject(world_fault_of(cell_.strike));
    } else {
      disk_.fill();
    }
    enter(Phase::hold, run_.strike_s);
  }

  void sample(const control::Controller& controller, const sim::SimWorld& world) {
    Sample sample;
    sample.t_s = world.now_s();
    sample.state = controller.state();
    app::bms::StatusSnapshot bms;
    app::bms::fill_status_snapshot(controller, {}, bms);
    sample.bms_fault_bits = bms.fault_bits;
    sample.bms_faults_present_bits = bms.faults_present_bits;
    SafeTruth truth;
    truth.valve_shut = world.water().valve_opening <= 0.0;
    truth.pump_off = !world.water().pump_on;
    truth.axes_halted = world.axes_halted();
    truth.fault_relay_signalling = world.relays().fault;
    truth.bms_reports_a_fault = bms.fault_bits != 0;
    truth.line_safe = world.in_safe_state();
    sample.safe = safe_for(cell_.strike, truth);
    if (robot_closes_valve(cell_.strike) && cell_.strike != Strike::output_failed_pump) {
      sample.safe_since_s = world.safe_since_s();  // to the device step
    } else {
      // To the cycle: the world knows only its own safe state's start.
      if (!sample.safe) {
        safe_since_s_.reset();
      } else if (!safe_since_s_) {
        safe_since_s_ = sample.t_s;
      }
      sample.safe_since_s = safe_since_s_;
    }
    sample.pump_on = world.water().pump_on;
    sample.fault_relay_signalling = truth.fault_relay_signalling;
    sample.axes_halted = world.axes_halted();
    sample.axes_still_since_s = world.axes_still_since_s();
    const sim::SimWorld::JointSpeeds speeds = world.true_joint_speeds();
    sample.joint_speed_dps = std::max(std::abs(speeds.theta1_dps), std::abs(speeds.theta2_dps));
    sample.valve_open = !truth.valve_shut;
    sample.water_kept = sample.state == SupervisorState::fault && sample.valve_open;
    sample.faults_present = controller.status().faults_present;
    run_.hold.push_back(sample);
  }

  // A jam takes effect at the move it stops, which may come late in the
  // hold (with stop_first = false, locate turns to the fire's view at
  // once): held from then as long, so that its stillness bound ends inside
  // the hold.
  double hold_until_s(const sim::SimWorld& world) const {
    double until_s = run_.strike_s + hold_s_;
    if (cell_.strike != Strike::filter_stuck) return until_s;
    for (const sim::FaultEvent& event : world.faults()) {
      if (event.kind == sim::FaultKind::filter_stuck && event.at_s >= run_.strike_s) {
        until_s = std::max(until_s, event.at_s + hold_s_);
      }
    }
    return until_s;
  }

  void hold(control::Controller& controller, sim::SimWorld& world, double now_s) {
    sample(controller, world);
    const bool mid_hold_reset_applies =
        cause_shows_in_fault(cell_.strike) && expected(cell_).reaction == Reaction::fault;
    if (mid_hold_reset_applies && !run_.mid_hold_reset_s &&
        now_s >= run_.strike_s + kMidHoldResetS && controller.state() == SupervisorState::fault) {
      controller.request_reset();  // must be refused: the cause lasts
      run_.mid_hold_reset_s = now_s;
    }
    if (now_s < hold_until_s(world)) return;
    for (const hal::Axis* axis : {&world.devices().azimuth, &world.devices().elevation}) {
      const hal::AxisStatus status = axis->status();
      if (status.fault != hal::AxisFault::communication_lost) {
        run_.axes_enabled_at_clear &= status.enabled;
      }
    }
    if (const auto kind = world_fault(cell_.strike)) {
      world.clear(*kind);
      // A jam takes effect at the move it stops: the world knows when.
      if (*kind == sim::FaultKind::filter_stuck) {
        for (const sim::FaultEvent& event : world.faults()) {
          if (event.kind == *kind && event.at_s >= run_.strike_s) run_.effect_s = event.at_s;
        }
      } else {
        run_.effect_s = run_.strike_s;
      }
    } else {
      run_.effect_s = run_.strike_s;
    }
    if (first_fault_) world.clear(*first_fault_);
    run_.cleared_s = now_s;
    enter(Phase::recover, now_s);
  }

  void recover(control::Controller& controller, double now_s) {
    if (controller.state() == SupervisorState::fault) {
      controller.request_reset();
      if (now_s > phase_since_s_ + kRecoverLimitS) phase_ = Phase::works;  // fails: not recovered
      return;
    }
    run_.recovered_s = now_s;
    if (in_maintenance()) controller.request_maintenance(false);
    enter(Phase::works, now_s);
  }

  void linger(const control::Controller& controller, const sim::SimWorld& world, double now_s) {
    if (!disk_freed_ && (disk_.failed_once() || now_s > phase_since_s_ + kDiskGiveUpS)) {
      disk_.free();
      disk_freed_ = true;
    }
    if (disk_freed_ && now_s >= phase_since_s_ + kLingerS) finish(controller, world);
  }

  Cell cell_;
  DiskHooks disk_;
  double hold_s_;
  Phase phase_ = Phase::start;
  double phase_since_s_ = 0.0;
  bool test_shots_asked_ = false;
  bool disk_freed_ = false;
  bool water_released_ = false;
  std::optional<double> test_water_since_s_;
  std::optional<sim::FaultKind> first_fault_;
  std::optional<double> safe_since_s_;  // safe_for, to the cycle
  CellRun run_;
};

sim::Scenario matrix_scenario(const Cell& cell) {
  sim::Scenario scenario = sim::load_scenario(kSource / "scenarios" / "fault_matrix.toml");
  if (cell.where == Where::maintenance) scenario.alarms.at(0).at_s = kMaintenanceAlarmS;
  if (cell.where == Where::test_shots) scenario.alarms.at(0).at_s = kTestShotsAlarmS;
  if (!robot_closes_valve(cell.strike)) scenario.supply.standing_pressure = kStandingPressure;
  return scenario;
}

CellRun run_plain(const Cell& cell, const app::FiretrackConfig& config,
                  const sim::Scenario& scenario) {
  sim::SimWorld world(scenario, config.robot, app::sim_wiring(config.control));
  const app::GeometryModel model(config);
  control::Controller controller(config.control, {model.localiser, model.aim_solver, model.jet},
                                 world.devices());
  CellScript script(cell, {});
  while (!script.done()) {
    controller.step();
    script.after_step(controller, world);
  }
  return script.take();
}

// The daemon's records observer, timed, with the cell's script after it.
class ScriptedRecording final : public app::CycleObserver {
 public:
  ScriptedRecording(CellScript& script, sim::SimWorld& world, app::IncidentEventFeed& recording,
                    app::DaemonSignals& signals)
      : script_(script), world_(world), recording_(recording), signals_(signals) {}

  void after_cycle(control::Controller& controller, const app::DaemonStatus& status) override {
    const auto started = std::chrono::steady_clock::now();
    recording_.after_cycle(controller, status);
    const double took_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
            .count();
    max_recording_ms = std::max(max_recording_ms, took_ms);
    script_.after_step(controller, world_);
    if (script_.done()) signals_.stop.store(true);
  }
  void stopping(const control::Controller& controller,
                std::chrono::steady_clock::time_point deadline) override {
    recording_.stopping(controller, deadline);
  }

  double max_recording_ms = 0.0;

 private:
  CellScript& script_;
  sim::SimWorld& world_;
  app::IncidentEventFeed& recording_;
  app::DaemonSignals& signals_;
};

std::vector<std::string> folder_problems(const std::filesystem::path& folder) {
  std::vector<std::string> problems;
  const std::string name = folder.filename().string();
  const app::records::EventsRead read = app::records::read_events(folder / "events.jsonl");
  if (!read.error.empty()) problems.push_back(name + ": " + read.error);
  if (read.torn_tail_discarded) problems.push_back(name + ": a torn last line");
  for (std::size_t index = 0; index < read.lines.size(); ++index) {
    const nlohmann::json event = nlohmann::json::parse(read.lines[index]);
    if (event.value("seq", -1) != static_cast<int>(index)) {
      problems.push_back(name + ": line " + std::to_string(index) + " has seq " +
                         std::to_string(event.value("seq", -1)));
      break;
    }
  }
  if (read.lines.empty() ||
      nlohmann::json::parse(read.lines.front()).value("kind", "") != "incident_begin") {
    problems.push_back(name + ": does not begin with incident_begin");
  }
  if (!std::filesystem::exists(folder / "summary.json")) {
    problems.push_back(name + ": no summary.json");
  }
  return problems;
}

CellRun run_in_daemon(const Cell& cell, app::FiretrackConfig config,
                      const sim::Scenario& scenario) {
  const app::records::testing::TempDir directory;
  config.records.directory = directory.path();
  app::records::testing::FakeRecordFiles files;
  DiskFigures disk;
  CellRun run;
  {
    app::records::IncidentLog log(config.records, files);
    app::IncidentEventFeed recording(log, config.records.snapshot_period_s);
    app::DeviceSet devices(config, scenario);
    app::Daemon daemon(config, devices, {});
    app::DaemonSignals signals;
    DiskHooks hooks;
    hooks.fill = [&] { files.fail(app::records::testing::FileOp::write, ENOSPC); };
    hooks.free = [&] { files.stop_failing(); };
    hooks.failed_once = [&] { return log.status().write_errors > 0; };
    CellScript script(cell, hooks);
    ScriptedRecording observer(script, *devices.world(), recording, signals);
    daemon.add_observer(observer);
    daemon.run(signals);
    run = script.take();
    disk.max_recording_ms = observer.max_recording_ms;
    disk.status = log.status();
  }
  for (const auto& entry : std::filesystem::directory_iterator(directory.path())) {
    if (!entry.is_directory()) continue;
    ++disk.folders;
    for (std::string& problem : folder_problems(entry.path())) {
      disk.folder_problems.push_back(std::move(problem));
    }
  }
  const CellRun healthy = run_plain(cell, config, scenario);
  disk.healthy_transitions = healthy.transitions;
  disk.healthy_end_s = healthy.end_s;
  run.disk = std::move(disk);
  return run;
}

// Joint 2 for a test shot that the model says lands kTestShotRangeM out.
double test_shot_elevation_deg(const app::FiretrackConfig& config) {
  const app::GeometryModel model(config);
  const double azimuth_rad = kTestShotAzimuthDeg * M_PI / 180.0;
  const Eigen::Vector2d ground(kTestShotRangeM * std::cos(azimuth_rad),
                               kTestShotRangeM * std::sin(azimuth_rad));
  return model.aim_solver.aim(ground, kTestShotAzimuthDeg).command.theta2_deg;
}

}  // namespace

app::FiretrackConfig matrix_config(const Cell& cell) {
  app::FiretrackConfig config = app::load_config(kSource / "config" / "sim.toml");
  // Soak, verify and the IR checks shorter than by default, so that the
  // states after a fire is out come sooner; nothing the faults do depends
  // on them.
  config.control.soak.soak_s = 3.0;
  config.control.soak.verify_s = 2.0;
  // The matrix's pans lie in the inner ring, which is swept first here so
  // that the states come within seconds whatever the shipped order.
  config.control.scan.order = control::ScanOrder::inner_first;
  config.control.track.ir_check_period_s = 2.0;
  config.control.faults.fail_operational_max_s = kKeptWaterS;
  config.control.faults.water_stop_s = kMatrixWaterStopS;
  for (std::size_t index = 0; index < control::kTransitionReasonCount; ++index) {
    const auto reason = static_cast<control::TransitionReason>(index);
    if (!control::is_fault_reason(reason)) continue;
    if (cell.variant == Variant::keep_water && control::fail_operational_allowed(reason)) {
      config.control.faults.safe_state[reason] = control::SafeState::keep_water;
    } else if (cell.variant == Variant::stop_and_disable) {
      config.control.faults.safe_state[reason] = control::SafeState::stop_and_disable;
    }
  }
  config.control.test_shots.enabled = true;
  config.control.test_shots.azimuths_deg = {kTestShotAzimuthDeg};
  config.control.test_shots.elevations_deg = {test_shot_elevation_deg(config)};
  if (config.devices) config.devices->sim.speed = 0.0;  // the daemon, as fast as it runs
  return config;
}

CellRun run_cell(const Cell& cell) {
  const app::FiretrackConfig config = matrix_config(cell);
  const sim::Scenario scenario = matrix_scenario(cell);
  if (cell.strike == Strike::disk_full) return run_in_daemon(cell, config, scenario);
  return run_plain(cell, config, scenario);
}

std::string CellRun::log() const {
  std::ostringstream text;
  text.precision(3);
  text << std::fixed << "strike at " << strike_s << " s";
  if (effect_s) text << ", took effect at " << *effect_s << " s";
  if (cleared_s) text << ", cleared at " << *cleared_s << " s";
  if (recovered_s) text << ", recovered at " << *recovered_s << " s";
  if (works_s) text << ", water on a fire again at " << *works_s << " s";
  text << "\n";
  for (const control::TransitionRecord& record : transitions) {
    text << "  " << hal::seconds(record.at.time_since_epoch()) << " s  " << name(record.from)
         << " -> " << name(record.to) << " (" << name(record.reason)
         << (record.detail.empty() ? "" : ": " + record.detail) << ")\n";
  }
  return text.str();
}

namespace {

// The start of the run of samples, ending at the last one, for which
// `holds` is true; none where the last sample fails it.
template <typename Holds, typename Since>
std::optional<double> final_run_start(const std::vector<Sample>& samples, double from_s,
                                      Holds holds, Since since) {
  std::optional<double> start;
  for (const Sample& sample : samples) {
    if (sample.t_s < from_s) continue;
    if (!holds(sample)) {
      start.reset();
    } else if (!start) {
      start = since(sample);
    }
  }
  return start;
}

}  // namespace

std::optional<double> safe_after_s(const std::vector<Sample>& samples, double from_s) {
  // The world's own since, which a blip between two samples resets; a
  // world already safe before the fault took effect counts from then: 0.
  if (samples.empty() || !samples.back().safe || !samples.back().safe_since_s) {
    return std::nullopt;
  }
  return std::max(*samples.back().safe_since_s - from_s, 0.0);
}

std::optional<double> axes_still_after_s(const std::vector<Sample>& samples, double from_s) {
  if (samples.empty() || !samples.back().axes_still_since_s) return std::nullopt;
  return std::max(*samples.back().axes_still_since_s - from_s, 0.0);
}

std::optional<double> still_after_s(const std::vector<Sample>& samples, double from_s) {
  const auto safe = safe_after_s(samples, from_s);
  const auto still = axes_still_after_s(samples, from_s);
  if (!safe || !still) return std::nullopt;
  return std::max(*safe, *still);
}

std::optional<double> halted_after_s(const std::vector<Sample>& samples, double from_s) {
  // Sampled after each cycle: a halt is commanded within a cycle, so the
  // sample's time is the command's.
  const auto start = final_run_start(
      samples, from_s, [](const Sample& sample) { return sample.axes_halted; },
      [](const Sample& sample) { return sample.t_s; });
  if (!start) return std::nullopt;
  return std::max(*start - from_s, 0.0);
}

double water_in_fault_s(const std::vector<Sample>& samples) {
  double total_s = 0.0;
  for (std::size_t index = 1; index < samples.size(); ++index) {
    const Sample& sample = samples[index];
    if (sample.state == SupervisorState::fault && sample.valve_open) {
      total_s += sample.t_s - samples[index - 1].t_s;
    }
  }
  return total_s;
}

}  // namespace firetrack::hil
