// The fault matrix (docs/fault-matrix.md): every fault kind struck in every
// state, one ctest test per cell (Hil/FaultMatrix.Cell/<strike>_in_<state>
// [_<safe state>]). Each cell checks the reaction the docs promise against
// the world's truth and prints one line, "fault-matrix: ...", with its
// figures: the worst cases in the docs are read from those lines.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>

#include "fault_matrix_run.hpp"
#include "firetrack/app/bms/status_snapshot.hpp"

namespace firetrack::hil {
namespace {

using control::SupervisorState;
using control::TransitionReason;
using control::TransitionRecord;

double at_s(const TransitionRecord& record) { return hal::seconds(record.at.time_since_epoch()); }

// Transitions in (from_s, to_s]: the strike comes after its cycle's own.
std::vector<TransitionRecord> between(const CellRun& run, double from_s, double to_s) {
  std::vector<TransitionRecord> found;
  for (const TransitionRecord& record : run.transitions) {
    if (at_s(record) > from_s + 1e-9 && at_s(record) <= to_s + 1e-9) found.push_back(record);
  }
  return found;
}

const TransitionRecord* first_fault_after(const CellRun& run, double from_s) {
  for (const TransitionRecord& record : run.transitions) {
    if (record.to == SupervisorState::fault && at_s(record) > from_s + 1e-9) return &record;
  }
  return nullptr;
}

bool spraying(Where where) { return where == Where::spray_track || where == Where::soak; }

// Kept by the world's valve: open in fault for longer than the safe
// state's bound (a stop closes it a device step after the fault's cycle).
bool any_kept(const CellRun& run) { return water_in_fault_s(run.hold) > kSafeWithinS; }

// The joints' true speed at the last sample up to at_s.
double joint_speed_at_dps(const std::vector<Sample>& hold, double at_s) {
  double speed_dps = 0.0;
  for (const Sample& sample : hold) {
    if (sample.t_s <= at_s) speed_dps = sample.joint_speed_dps;
  }
  return speed_dps;
}

// Still within the bound, or within the safe state's bound plus the braking
// from the joints' true speed when the fault came and a settling time.
double still_within_s(const CellRun& run, double speed_at_fault_dps) {
  const double braking_s = speed_at_fault_dps / run.max_acceleration_dps2;
  return std::max(kStillWithinS, kSafeWithinS + braking_s + kSettleS);
}

void expect_fault(const Cell& cell, const CellRun& run, const std::string& log) {
  ASSERT_TRUE(run.effect_s) << "the fault never took effect\n" << log;
  const TransitionRecord* fault = first_fault_after(run, run.strike_s);
  ASSERT_NE(fault, nullptr) << "no fault\n" << log;
  EXPECT_EQ(fault->reason, *fault_reason(cell.strike)) << log;
  const double detected_s = at_s(*fault) - *run.effect_s;
  const Expectation expectation = expected(cell);
  EXPECT_GE(detected_s, 0.0) << log;
  EXPECT_LE(detected_s, expectation.detect_within_s) << log;
  // A fault that shows only later (water that does not stop) has its safe
  // state as late.
  const double late_s = expectation.detect_within_s - kSafeWithinS;
  if (!robot_closes_valve(cell.strike)) {
    // Nothing the robot does closes the valve: the pump stopped, the axes
    // halted, and the fault relay and the BMS say so, for the rest of the
    // hold (safe_for); the fault's own bit among the faults present.
    const auto safe = safe_after_s(run.hold, *run.effect_s);
    ASSERT_TRUE(safe) << "the pump not off or the fault not reported at the end of the hold\n"
                      << log;
    EXPECT_LE(*safe, kSafeWithinS + late_s) << log;
    const auto still = still_after_s(run.hold, *run.effect_s);
    ASSERT_TRUE(still) << "not safe and still at the end of the hold\n" << log;
    const double speed_at_fault_dps = joint_speed_at_dps(run.hold, at_s(*fault));
    EXPECT_LE(*still, late_s + still_within_s(run, speed_at_fault_dps))
        << "the joints at " << speed_at_fault_dps << " deg/s when the fault came\n"
        << log;
    const Sample& last = run.hold.back();
    EXPECT_FALSE(last.pump_on) << log;
    EXPECT_TRUE(last.fault_relay_signalling) << log;
    EXPECT_NE(last.bms_faults_present_bits & app::bms::fault_bit(*fault_reason(cell.strike)), 0)
        << "the BMS does not report " << control::name(*fault_reason(cell.strike)) << "\n"
        << log;
    return;
  }
  if (cell.strike == Strike::frames_corrupted) {
    EXPECT_NE(fault->detail.find("the frames arrive unusable"), std::string::npos) << log;
  }
  const bool keep_configured = cell.variant == Variant::keep_water && may_keep_water(cell.strike);
  const bool should_keep =
      keep_configured && spraying(cell.where) && run.water_at_strike;  // test water: never
  EXPECT_EQ(any_kept(run), should_keep) << log;
  if (should_keep) {
    // Fail-operational: the axes halt at once, the water flows on for the
    // configured time only, then the whole safe state.
    const auto halted = halted_after_s(run.hold, *run.effect_s);
    ASSERT_TRUE(halted) << log;
    EXPECT_LE(*halted, kSafeWithinS) << log;
    // And stand still while the kept water flows: judged at its last
    // sample, before the jet's reaction goes and the gears spring back.
    const auto last_kept = std::find_if(run.hold.rbegin(), run.hold.rend(), [](const Sample& s) {
      return s.state == SupervisorState::fault && s.valve_open;
    });
    ASSERT_NE(last_kept, run.hold.rend()) << log;
    const std::vector<Sample> while_kept(run.hold.begin(), last_kept.base());
    const auto axes_still = axes_still_after_s(while_kept, *run.effect_s);
    ASSERT_TRUE(axes_still) << "the axes move while the water is kept\n" << log;
    EXPECT_LE(*axes_still, kStillWithinS) << log;
    const double kept_s = water_in_fault_s(run.hold);
    EXPECT_GE(kept_s, kKeptWaterS - 0.1) << log;
    EXPECT_LE(kept_s, kKeptWaterS + kSafeWithinS) << log;
    const auto safe = safe_after_s(run.hold, *run.effect_s);
    ASSERT_TRUE(safe) << "never safe once the kept water ran out\n" << log;
    EXPECT_LE(*safe, detected_s + kKeptWaterS + kSafeWithinS) << log;
    // The jet's reaction gone, the joints spring back by the gears' give:
    // still again within a device step or two.
    const auto still = still_after_s(run.hold, *run.effect_s);
    ASSERT_TRUE(still) << "not safe and still at the end of the hold\n" << log;
    EXPECT_LE(*still, detected_s + kKeptWaterS + kSafeWithinS) << log;
  } else {
    const auto safe = safe_after_s(run.hold, *run.effect_s);
    ASSERT_TRUE(safe) << "not in the safe state at the end of the hold\n" << log;
    EXPECT_LE(*safe, kSafeWithinS + late_s) << log;
    EXPECT_LE(water_in_fault_s(run.hold), kSafeWithinS) << log;
    const auto still = still_after_s(run.hold, *run.effect_s);
    ASSERT_TRUE(still) << "not safe and still at the end of the hold\n" << log;
    // A fault in locate may find the joints at sweep speed (with stop_first
    // = false it turns straight from the sweep): the bound allows their
    // braking, as above.
    const double speed_at_fault_dps = joint_speed_at_dps(run.hold, at_s(*fault));
    EXPECT_LE(*still, late_s + still_within_s(run, speed_at_fault_dps))
        << "the joints at " << speed_at_fault_dps << " deg/s when the fault came\n"
        << log;
  }
  if (run.mid_hold_reset_s) {
    for (const Sample& sample : run.hold) {
      if (sample.t_s < *run.mid_hold_reset_s) continue;
      ASSERT_EQ(sample.state, SupervisorState::fault)
          << "a reset with the cause still there was taken at " << sample.t_s << " s\n"
          << log;
    }
  }
  if (cell.variant == Variant::stop_and_disable) {
    EXPECT_FALSE(run.axes_enabled_at_clear) << "the drives are still powered\n" << log;
  }
}

void expect_no_change(const Cell& cell, const CellRun& run, const std::string& log) {
  const double until_s = run.cleared_s.value_or(run.end_s);
  for (const TransitionRecord& record : between(run, run.strike_s, until_s)) {
    EXPECT_NE(record.to, SupervisorState::fault) << "a wrong fault\n" << log;
    if (cell.strike == Strike::alarm_chatter) {
      EXPECT_NE(record.reason, TransitionReason::alarm_raised) << log;
      EXPECT_NE(record.reason, TransitionReason::alarm_cleared) << log;
    }
  }
  switch (cell.where) {
    case Where::idle:
    case Where::scan:
    case Where::locate:
    case Where::verify:
    case Where::maintenance:
      // After the strike's own cycle, whose commands take effect at the
      // next device step (verify closes the soak's water).
      for (const Sample& sample : run.hold) {
        if (sample.t_s <= run.strike_s) continue;
        EXPECT_FALSE(sample.valve_open) << "water at " << sample.t_s << " s\n" << log;
      }
      break;
    default:
      break;
  }
}

void expect_test_shots_abort(const CellRun& run, const std::string& log) {
  EXPECT_EQ(run.test_shots.phase, control::TestShotPhase::aborted) << log;
  EXPECT_EQ(run.test_shots.abort_reason, "the fire alarm was raised") << log;
  EXPECT_EQ(first_fault_after(run, run.strike_s), nullptr) << log;
  const auto safe = safe_after_s(run.hold, run.strike_s);
  ASSERT_TRUE(safe) << log;
  EXPECT_LE(*safe, kSafeWithinS) << log;
  const auto still = still_after_s(run.hold, run.strike_s);
  ASSERT_TRUE(still) << "not safe and still at the end of the hold\n" << log;
  EXPECT_LE(*still, kStillWithinS) << log;
}

void expect_second_fault(const Cell& cell, const CellRun& run, const std::string& log) {
  ASSERT_TRUE(run.first_fault_s) << "the first fault never came\n" << log;
  ASSERT_FALSE(run.hold.empty());
  for (const Sample& sample : run.hold) {
    EXPECT_EQ(sample.state, SupervisorState::fault) << "left fault at " << sample.t_s << "\n"
                                                    << log;
  }
  const bool kept_at_strike = run.hold.front().water_kept;
  const auto reason = fault_reason(cell.strike);
  // A flow lost or a valve stuck shows only with the water kept (the valve
  // stuck open then: the flow goes on once the kept water is closed).
  const bool acts =
      cause_shows_in_fault(cell.strike) ||
      ((cell.strike == Strike::flow_lost || cell.strike == Strike::valve_stuck) && kept_at_strike);
  if (acts) {
    const bool reported = std::any_of(run.hold.begin(), run.hold.end(), [&](const Sample& sample) {
      return sample.faults_present.test(static_cast<std::size_t>(*reason));
    });
    EXPECT_TRUE(reported) << "the second fault is not among the faults present\n" << log;
  }
  // Still by the end of the hold: the first fault's halt may still be
  // braking when the second strikes.
  const auto still = still_after_s(run.hold, *run.first_fault_s);
  ASSERT_TRUE(still) << "not safe and still at the end of the hold\n" << log;
  if (cell.variant != Variant::keep_water) {
    for (const Sample& sample : run.hold) {
      EXPECT_TRUE(sample.safe) << "not safe at " << sample.t_s << " s\n" << log;
    }
    EXPECT_LE(*still, kStillWithinS) << log;
    return;
  }
  ASSERT_TRUE(kept_at_strike) << "the first fault did not keep the water\n" << log;
  // A valve stuck open or energised goes unseen while the kept water is
  // meant to flow: it shows once that water is closed.
  const bool seen_with_the_water_on =
      cell.strike != Strike::valve_stuck && cell.strike != Strike::valve_stuck_energised;
  const bool closes_now = acts && !may_keep_water(cell.strike) && seen_with_the_water_on;
  const double closed_by_s =
      closes_now ? run.strike_s + kSafeWithinS : *run.first_fault_s + kKeptWaterS + kSafeWithinS;
  for (const Sample& sample : run.hold) {
    if (sample.t_s >= closed_by_s) {
      EXPECT_TRUE(sample.safe) << "not safe at " << sample.t_s << " s\n" << log;
    } else if (!closes_now && sample.t_s < *run.first_fault_s + kKeptWaterS - 0.1) {
      EXPECT_TRUE(sample.valve_open) << "kept water closed at " << sample.t_s << " s\n" << log;
    }
  }
}

void expect_disk(const CellRun& run, const std::string& log) {
  ASSERT_TRUE(run.disk);
  const DiskFigures& disk = *run.disk;
  EXPECT_GT(disk.status.write_errors, 0u) << "the full disk was never written to\n" << log;
  EXPECT_NE(disk.status.last_error.find("ENOSPC"), std::string::npos) << disk.status.last_error;
  EXPECT_LT(disk.max_recording_ms, 250.0) << "the records held up a cycle";
  EXPECT_GT(disk.folders, 0u);
  for (const std::string& problem : disk.folder_problems) ADD_FAILURE() << problem;
  // The incident unchanged: every transition as on a healthy disk.
  std::vector<TransitionRecord> daemon;
  for (const TransitionRecord& record : run.transitions) {
    if (at_s(record) <= disk.healthy_end_s + 1e-9) daemon.push_back(record);
  }
  ASSERT_EQ(daemon.size(), disk.healthy_transitions.size()) << log;
  for (std::size_t index = 0; index < daemon.size(); ++index) {
    const TransitionRecord& full = daemon[index];
    const TransitionRecord& healthy = disk.healthy_transitions[index];
    EXPECT_EQ(full.at, healthy.at) << index << "\n" << log;
    EXPECT_EQ(full.reason, healthy.reason) << index << "\n" << log;
    EXPECT_EQ(full.to, healthy.to) << index << "\n" << log;
    EXPECT_EQ(full.detail, healthy.detail) << index << "\n" << log;
  }
}

std::string seconds_text(const std::optional<double>& value, const char* absent) {
  if (!value) return absent;
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", *value);
  return text;
}

// One line per cell, key=value, for docs/fault-matrix.md's figures: from
// the fault taking effect, the transition to fault (detected_s), the world
// in the safe state for good (safe_s; with kept water, after it), the axes
// halted for good (halted_s), and the water the world let out in fault.
void print_summary(const Cell& cell, const CellRun& run) {
  const double from_s = run.effect_s.value_or(run.strike_s);
  std::string fault = "-";
  std::optional<double> detected;
  if (const TransitionRecord* record = first_fault_after(run, run.strike_s)) {
    fault = std::string(control::name(record->reason));
    detected = at_s(*record) - from_s;
  }
  std::printf(
      "fault-matrix: %s variant=%s strike_s=%.3f fault=%s detected_s=%s safe_s=%s halted_s=%s "
      "still_s=%s water_in_fault_s=%.3f recovered=%s works_again=%s\n",
      cell_name(cell).c_str(), std::string(name(cell.variant)).c_str(), run.strike_s, fault.c_str(),
      seconds_text(detected, "-").c_str(),
      seconds_text(safe_after_s(run.hold, from_s), "never").c_str(),
      seconds_text(halted_after_s(run.hold, from_s), "never").c_str(),
      seconds_text(still_after_s(run.hold, from_s), "never").c_str(), water_in_fault_s(run.hold),
      run.recovered_s ? "yes" : "no", run.works_s ? "yes" : "no");
}

class FaultMatrix : public ::testing::TestWithParam<Cell> {};

TEST_P(FaultMatrix, Cell) {
  const Cell cell = GetParam();
  const CellRun run = run_cell(cell);
  const std::string log = run.log();
  ASSERT_TRUE(run.reached) << "never reached " << name(cell.where) << "\n" << log;
  print_summary(cell, run);
  const Expectation expectation = expected(cell);
  SCOPED_TRACE(expectation.why);
  switch (expectation.reaction) {
    case Reaction::fault:
      expect_fault(cell, run, log);
      break;
    case Reaction::at_next_move:
      if (run.effect_s) {
        expect_fault(cell, run, log);
      } else {
        expect_no_change(cell, run, log);
      }
      break;
    case Reaction::none:
      expect_no_change(cell, run, log);
      break;
    case Reaction::test_shots_abort:
      expect_test_shots_abort(run, log);
      break;
    case Reaction::second_fault:
      expect_second_fault(cell, run, log);
      break;
  }
  if (cell.strike == Strike::disk_full) expect_disk(run, log);
  // Every cell: cleared and reset, the robot is out of fault and puts water
  // on a fire again.
  EXPECT_TRUE(run.recovered_s) << "still in fault after the reset\n" << log;
  EXPECT_TRUE(run.works_s) << "no water on a fire after recovering\n" << log;
}

INSTANTIATE_TEST_SUITE_P(Hil, FaultMatrix, ::testing::ValuesIn(matrix_cells()),
                         [](const ::testing::TestParamInfo<Cell>& info) {
                           return cell_name(info.param);
                         });

}  // namespace
}  // namespace firetrack::hil
