#include "firetrack/drivers/cia402/cia402_axis.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <exception>

#include "axis_bus.hpp"
#include "axis_shared.hpp"
#include "firetrack/drivers/cia402/canopen.hpp"
#include "firetrack/drivers/cia402/socketcan.hpp"

namespace firetrack::drivers {

namespace {

using Kind = cia402::MotionRequest::Kind;

std::string joined(const std::vector<std::string>& problems) {
  std::string text;
  for (const std::string& problem : problems) text += (text.empty() ? "" : "; ") + problem;
  return text;
}

}  // namespace

Cia402Axis::Cia402Axis(const Cia402AxisConfig& config, CanTransport transport,
                       const hal::Clock& clock)
    : config_(config),
      clock_(clock),
      shared_(std::make_unique<AxisShared>()),
      transport_(std::make_unique<CanTransport>(std::move(transport))) {
  if (const auto problems = validate(config); !problems.empty()) {
    // No bus thread: the axis reports why until the configuration is fixed.
    shared_->status.fault = hal::AxisFault::drive_fault;
    shared_->status.fault_detail = "cia402 node " + std::to_string(config.node_id) +
                                   ": invalid configuration: " + joined(problems);
    spdlog::error("{}", shared_->status.fault_detail);
    return;
  }
  bus_ = std::make_unique<AxisBus>(config_, *transport_, *shared_, clock_);
  thread_ = std::thread([this] { run_bus(); });
}

Cia402Axis::~Cia402Axis() {
  {
    std::lock_guard lock(shared_->mutex);
    shared_->stop = true;
  }
  shared_->stop_signal.notify_all();
  transport_->wake();
  if (thread_.joinable()) thread_.join();
}

void Cia402Axis::run_bus() {
  try {
    bus_->run();
  } catch (const std::exception& error) {
    // Nothing may escape a thread; the axis says why it stopped.
    std::lock_guard lock(shared_->mutex);
    shared_->status.fault = hal::AxisFault::communication_lost;
    shared_->status.fault_detail = std::string("cia402 bus thread stopped: ") + error.what();
    shared_->status.enabled = false;
    shared_->status.settled = false;
    spdlog::error("{}", shared_->status.fault_detail);
  }
}

void Cia402Axis::command(const AxisMotionCommand& motion) {
  // Called with the mutex held.
  shared_->commands.motion = motion;
  ++shared_->commands.motion_sequence;
  shared_->status.settled = false;
  if (motion.kind == Kind::move) shared_->status.target_deg = motion.position_deg;
  transport_->wake();
}

void Cia402Axis::reject(const char* what) {
  std::uint64_t suppressed = 0;
  bool log = false;
  {
    std::lock_guard lock(shared_->mutex);
    log = shared_->rejected_command_log.allow(clock_.now(), suppressed);
  }
  // Outside the lock: the bus thread never waits on a log sink.
  if (log) {
    spdlog::warn("cia402 node {}: ignored {}{}", config_.node_id, what,
                 suppressed ? " (" + std::to_string(suppressed) + " more since the last report)"
                            : std::string());
  }
}

void Cia402Axis::enable() {
  std::lock_guard lock(shared_->mutex);
  shared_->commands.enable_requested = true;
  transport_->wake();
}

void Cia402Axis::disable() {
  std::lock_guard lock(shared_->mutex);
  shared_->commands.enable_requested = false;
  command({Kind::hold, 0.0, 0.0});
}

void Cia402Axis::move_to(double position_deg, double speed_dps) {
  if (!std::isfinite(position_deg) || !std::isfinite(speed_dps)) {
    reject("a move_to with a position or speed that is not a finite number");
    return;
  }
  std::lock_guard lock(shared_->mutex);
  // As with the simulated axis: nothing moves an axis that is not enabled.
  if (!shared_->commands.enable_requested) return;
  command({Kind::move, position_deg, speed_dps});
}

void Cia402Axis::halt() {
  std::lock_guard lock(shared_->mutex);
  command({Kind::halt, 0.0, 0.0});
}

void Cia402Axis::reset_fault() {
  std::lock_guard lock(shared_->mutex);
  ++shared_->commands.reset_requests;
  transport_->wake();
}

hal::AxisStatus Cia402Axis::status() const {
  std::lock_guard lock(shared_->mutex);
  return shared_->status;
}

Cia402Diagnostics Cia402Axis::diagnostics() const {
  std::lock_guard lock(shared_->mutex);
  return shared_->diagnostics;
}

Expected<std::unique_ptr<Cia402Axis>, std::string> open_cia402_axis(const Cia402AxisConfig& config,
                                                                    const hal::Clock& clock) {
  if (const auto problems = validate(config); !problems.empty()) {
    return unexpected("cia402 node " + std::to_string(config.node_id) +
                      ": invalid configuration: " + joined(problems));
  }
  auto transport = open_socketcan(
      config.interface, canopen::master_filters(static_cast<std::uint8_t>(config.node_id)));
  if (!transport) return unexpected(transport.error());
  return std::make_unique<Cia402Axis>(config, std::move(transport.value()), clock);
}

}  // namespace firetrack::drivers
