#pragma once
// The daemon's side of the BMS status server: each cycle it fills the
// snapshot and publishes it (wait-free), and takes the commands the server
// let through (reset, maintenance on and off, acknowledge) to the
// controller. The server itself runs on its own thread.

#include <memory>

#include "firetrack/app/bms/bms_commands.hpp"
#include "firetrack/app/bms/bms_config.hpp"
#include "firetrack/app/bms/bms_server.hpp"
#include "firetrack/app/bms/status_publisher.hpp"
#include "firetrack/app/bms/status_snapshot.hpp"
#include "firetrack/app/daemon/daemon.hpp"

namespace firetrack::app {

class BmsLink final : public CycleObserver {
 public:
  // Starts the server where [bms] enables it. One that cannot listen (the
  // port in use, say) is logged as an error and left off: fighting a fire
  // does not need the BMS.
  explicit BmsLink(const bms::BmsServerConfig& config);
  ~BmsLink() override;

  void after_cycle(control::Controller& controller, const DaemonStatus& status) override;
  void stopping(const control::Controller& controller,
                std::chrono::steady_clock::time_point deadline) override;

  bool serving() const { return server_ != nullptr; }

 private:
  bms::StatusPublisher publisher_;
  bms::BmsCommands commands_;
  bms::StatusSnapshot snapshot_;
  std::unique_ptr<bms::BmsServer> server_;
  bool maintenance_ = false;
};

}  // namespace firetrack::app
