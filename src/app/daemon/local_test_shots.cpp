#include "firetrack/app/daemon/local_test_shots.hpp"

#include <spdlog/spdlog.h>

namespace firetrack::app {

void LocalTestShots::after_cycle(control::Controller& controller, const DaemonStatus&) {
  if (outcome_ != LocalTestShotsOutcome::pending) return;
  if (!maintenance_asked_) {
    if (controller.status().alarm) {
      // Maintenance would inhibit a fire fight: not asked for at all.
      outcome_ = LocalTestShotsOutcome::alarm;
      spdlog::warn("test shots (--test-shots): not started, the fire alarm is active");
      return;
    }
    maintenance_asked_ = true;
    spdlog::info("test shots (--test-shots): entering maintenance");
    controller.request_maintenance(true);
    return;
  }
  const control::TestShotRun& run = controller.test_shots();
  if (run_asked_ == 0) {
    if (controller.state() == control::SupervisorState::maintenance) {
      run_asked_ = run.run + 1;
      controller.request_test_shots();
    } else if (controller.status().alarm) {
      outcome_ = LocalTestShotsOutcome::alarm;
      spdlog::warn("test shots (--test-shots): not started, the fire alarm is active");
      controller.request_maintenance(false);
    } else if (controller.state() != control::SupervisorState::idle) {
      // A fault, or an incident already under way: not the moment.
      outcome_ = LocalTestShotsOutcome::aborted;
      spdlog::error("test shots (--test-shots): not started, the robot is in {}",
                    control::name(controller.state()));
      controller.request_maintenance(false);
      stop_.store(true);
    }
    return;
  }
  if (run.run < run_asked_ || run.phase == control::TestShotPhase::running) return;
  controller.request_maintenance(false);
  if (run.aborted_by_alarm) {
    outcome_ = LocalTestShotsOutcome::alarm;
    spdlog::warn(
        "test shots (--test-shots): the fire alarm ended them; maintenance released, "
        "carrying on as the fire controller");
    return;
  }
  outcome_ = run.phase == control::TestShotPhase::complete ? LocalTestShotsOutcome::complete
                                                           : LocalTestShotsOutcome::aborted;
  stop_.store(true);
}

}  // namespace firetrack::app
