#include "firetrack/app/daemon/systemd_notifier.hpp"

#include <spdlog/spdlog.h>
#include <systemd/sd-daemon.h>

#include <cstdint>

namespace firetrack::app {
namespace {

// Without a watchdog the status is still refreshed this often.
constexpr std::chrono::milliseconds kStatusPeriod{1000};

void notify(const std::string& message) {
  // Not under systemd (no NOTIFY_SOCKET) this does nothing, by design.
  if (const int result = sd_notify(0, message.c_str()); result < 0) {
    spdlog::warn("sd_notify({}) failed: error {}", message.substr(0, message.find('=')), -result);
  }
}

}  // namespace

SystemdNotifier::SystemdNotifier() {
  std::uint64_t watchdog_us = 0;
  if (sd_watchdog_enabled(0, &watchdog_us) > 0) watchdog_ = std::chrono::microseconds(watchdog_us);
  thread_ = std::thread([this] { run(); });
}

SystemdNotifier::~SystemdNotifier() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void SystemdNotifier::ready() { notify("READY=1"); }

void SystemdNotifier::stopping() { notify("STOPPING=1\nSTATUS=stopping: outputs safe"); }

void SystemdNotifier::run() {
  // Half the watchdog interval, as sd_watchdog_enabled(3) advises.
  const auto period = watchdog_.count() > 0
                          ? std::chrono::duration_cast<std::chrono::milliseconds>(watchdog_ / 2)
                          : kStatusPeriod;
  std::uint64_t last_cycles = cycles_.load();
  int last_state = -1;
  std::unique_lock lock(mutex_);
  while (!wake_.wait_for(lock, period, [this] { return stop_; })) {
    const std::uint64_t cycles = cycles_.load(std::memory_order_relaxed);
    const int state = state_.load(std::memory_order_relaxed);
    std::string message;
    if (watchdog_.count() > 0 && cycles != last_cycles) message = "WATCHDOG=1\n";
    if (state != last_state) {
      message +=
          "STATUS=" + std::string(control::name(static_cast<control::SupervisorState>(state)));
    }
    last_cycles = cycles;
    last_state = state;
    if (!message.empty()) notify(message);
  }
}

}  // namespace firetrack::app
