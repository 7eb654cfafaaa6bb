#include "firetrack/app/daemon/bms_link.hpp"

#include <spdlog/spdlog.h>

#include "firetrack/app/bms/snapshot_fill.hpp"

namespace firetrack::app {

BmsLink::BmsLink(const bms::BmsServerConfig& config) {
  if (!config.enabled) return;
  try {
    auto server = std::make_unique<bms::BmsServer>(config, publisher_, commands_);
    server->start();
    spdlog::info("BMS status server: Modbus TCP on {}:{}{}", config.address, server->port(),
                 config.commands_enabled ? ", commands from the allowed clients" : ", read-only");
    server_ = std::move(server);
  } catch (const std::exception& error) {
    spdlog::error("BMS status server not started: {}; the robot works without it", error.what());
  }
}

BmsLink::~BmsLink() {
  if (server_) server_->stop();
}

void BmsLink::after_cycle(control::Controller& controller, const DaemonStatus& status) {
  if (!server_) return;
  bms::LoopFigures figures;
  figures.cycle_p50_us = status.cycles.p50_us;
  figures.cycle_p99_us = status.cycles.p99_us;
  figures.cycle_max_us = status.cycles.max_us;
  figures.overruns = status.cycles.overruns;
  figures.uptime_s = status.uptime_s;
  figures.incidents = status.incidents + (status.in_incident ? 1u : 0u);
  figures.daemon_warnings = status.warnings;
  fill_status_snapshot(controller, figures, snapshot_);
  publisher_.publish(snapshot_);

  const bms::BmsRequests requests = commands_.take();
  if (!requests.any()) return;
  if (requests.reset_fault) {
    spdlog::info("BMS: reset requested");
    controller.request_reset();
  }
  if (requests.maintenance) {
    // Held until the BMS turns it off: the controller takes it each cycle.
    maintenance_ = *requests.maintenance;
    spdlog::info("BMS: maintenance {}", maintenance_ ? "on (inhibited)" : "off");
    controller.request_maintenance(maintenance_);
  }
  if (requests.acknowledge) spdlog::info("BMS: acknowledged");
  // Commands 5 and 6 act in maintenance only: elsewhere they lapse, said
  // in the journal and in register 39, never silently.
  const bool in_maintenance = controller.state() == control::SupervisorState::maintenance;
  if (requests.start_test_shots) {
    if (in_maintenance) {
      spdlog::info("BMS: test shots requested");
      controller.request_test_shots();
    } else {
      spdlog::warn(
          "BMS: start test shots (command 5) lapsed: taken in maintenance only, and the "
          "robot is in {} (command 2 first)",
          control::name(controller.state()));
      commands_.lapse(requests.sequence, bms::CommandCode::start_test_shots);
    }
  }
  if (requests.reset_aim_map) {
    if (in_maintenance) {
      spdlog::info("BMS: aim map reset requested");
      controller.request_aim_map_reset();
    } else {
      spdlog::warn(
          "BMS: reset the aim map (command 6) lapsed: taken in maintenance only, and the "
          "robot is in {} (command 2 first)",
          control::name(controller.state()));
      commands_.lapse(requests.sequence, bms::CommandCode::reset_aim_map);
    }
  }
}

void BmsLink::stopping(const control::Controller& controller,
                       std::chrono::steady_clock::time_point) {
  if (!server_) return;
  // The last snapshot says the outputs are safe, then the server stops.
  bms::LoopFigures figures;
  fill_status_snapshot(controller, figures, snapshot_);
  publisher_.publish(snapshot_);
  server_->stop();
}

}  // namespace firetrack::app
