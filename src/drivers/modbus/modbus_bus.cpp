#include "firetrack/drivers/modbus/modbus_bus.hpp"

#include <spdlog/spdlog.h>

#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "axis_poller.hpp"
#include "backoff.hpp"
#include "modbus_axis.hpp"
#include "modbus_link.hpp"

namespace firetrack::drivers {

using modbus_detail::AxisHealth;
using modbus_detail::AxisPoller;
using modbus_detail::Backoff;
using modbus_detail::Failure;
using modbus_detail::ModbusAxis;
using modbus_detail::ModbusLink;
using modbus_detail::RequestResult;

namespace {

void check_settings(const ModbusBusConfig& bus, const std::vector<ModbusAxisConfig>& axes) {
  std::vector<std::string> problems = validate(bus);
  for (const ModbusAxisConfig& axis : axes) {
    for (const std::string& problem : validate(axis)) problems.push_back(axis.name + "." + problem);
  }
  for (const std::string& problem : validate(bus, axes)) problems.push_back(problem);
  if (problems.empty()) return;
  std::string message = "modbus: invalid settings:";
  for (const std::string& problem : problems) message += "\n  " + problem;
  throw std::invalid_argument(message);
}

std::string where(const ModbusAxisConfig& axis, const ModbusLink& link) {
  return axis.name + " (unit " + std::to_string(axis.unit_id) + " on " + link.name() + ")";
}

}  // namespace

struct ModbusBus::Impl {
  Impl(ModbusBusConfig bus_config, std::vector<ModbusAxisConfig> axis_configs,
       const hal::Clock& bus_clock)
      : config(std::move(bus_config)),
        clock(bus_clock),
        link(config),
        reconnect(hal::from_seconds(config.reconnect_min_s),
                  hal::from_seconds(config.reconnect_max_s)) {
    const hal::Timestamp started = clock.now();
    for (const ModbusAxisConfig& axis : axis_configs) {
      axes.push_back(std::make_unique<ModbusAxis>(axis, where(axis, link),
                                                  hal::from_seconds(config.lost_after_s), clock,
                                                  [this] { wake(); }));
      pollers.push_back(
          std::make_unique<AxisPoller>(axis, config, where(axis, link), clock, started));
      axis_backoff.emplace_back(hal::from_seconds(config.reconnect_min_s),
                                hal::from_seconds(config.reconnect_max_s));
      next_attempt.push_back(started);
    }
    thread = std::thread([this] {
      try {
        run();
      } catch (const std::exception& error) {
        // Nothing may escape the thread; the axes report communication_lost
        // once lost_after_s has passed without a good answer.
        spdlog::critical("modbus {}: bus thread stopped: {}", link.name(), error.what());
      }
    });
  }

  ~Impl() {
    {
      std::lock_guard lock(wake_mutex);
      stopping = true;
    }
    wake_condition.notify_all();
    thread.join();
  }

  void wake() {
    {
      std::lock_guard lock(wake_mutex);
      woken = true;
    }
    wake_condition.notify_all();
  }

  void run();
  void connect(hal::Timestamp now);
  void serve_axes();
  void disconnect(hal::Timestamp now, const std::string& why);
  void publish(std::size_t index, AxisHealth::Change change);
  bool wait_until(hal::Timestamp deadline);

  const ModbusBusConfig config;
  const hal::Clock& clock;  // every time stamp and deadline of the bus
  ModbusLink link;          // the bus thread's alone
  std::vector<std::unique_ptr<ModbusAxis>> axes;
  std::vector<std::unique_ptr<AxisPoller>> pollers;
  std::vector<Backoff> axis_backoff;
  std::vector<hal::Timestamp> next_attempt;  // of an axis lost on a live bus
  Backoff reconnect;
  hal::Timestamp next_connect;
  hal::Timestamp connect_error_logged;
  std::string last_connect_error;

  mutable std::mutex link_mutex;
  ModbusLinkCounters link_counters;

  std::mutex wake_mutex;
  std::condition_variable wake_condition;
  bool woken = false;
  bool stopping = false;
  std::thread thread;
};

void ModbusBus::Impl::run() {
  next_connect = clock.now();
  for (;;) {
    const hal::Timestamp cycle_start = clock.now();
    if (!link.connected() && cycle_start >= next_connect) connect(cycle_start);
    if (link.connected()) {
      serve_axes();
    } else {
      for (std::size_t index = 0; index < pollers.size(); ++index) {
        publish(index, pollers[index]->record_unpolled(clock.now()));
      }
    }
    if (!wait_until(cycle_start + hal::from_seconds(config.poll_period_s))) break;
  }
  link.close();
}

// Waits for the next cycle or a new request; false when the bus is stopping.
// The deadline is on the injected clock; the wait is the OS's, for what is
// left of it, so that a request or the stop still ends it at once.
bool ModbusBus::Impl::wait_until(hal::Timestamp deadline) {
  std::unique_lock lock(wake_mutex);
  wake_condition.wait_for(lock, deadline - clock.now(), [this] { return stopping || woken; });
  woken = false;
  return !stopping;
}

void ModbusBus::Impl::connect(hal::Timestamp now) {
  std::string error;
  const bool opened = link.connect(error);
  {
    std::lock_guard lock(link_mutex);
    link_counters.connected = opened;
    if (opened) {
      ++link_counters.connects;
    } else {
      ++link_counters.connect_failures;
      link_counters.last_error = error;
    }
  }
  if (opened) {
    spdlog::info("modbus {}: connected", link.name());
    last_connect_error.clear();
    for (std::size_t index = 0; index < pollers.size(); ++index) {
      pollers[index]->forget_written();
      next_attempt[index] = now;
    }
    return;
  }
  next_connect = now + reconnect.next();
  // A port that stays away is logged when its error changes, else once a minute.
  if (error != last_connect_error || now - connect_error_logged >= std::chrono::minutes(1)) {
    spdlog::warn("modbus: {} (trying again)", error);
    last_connect_error = error;
    connect_error_logged = now;
  }
  const RequestResult failure{Failure::transport, error, true};
  for (std::size_t index = 0; index < pollers.size(); ++index) {
    publish(index, pollers[index]->record(failure, now));
  }
}

void ModbusBus::Impl::serve_axes() {
  for (std::size_t index = 0; index < pollers.size(); ++index) {
    AxisPoller& poller = *pollers[index];
    const hal::Timestamp now = clock.now();
    // A drive that has gone quiet on a live bus is asked less often, so
    // that its timeouts do not starve the others.
    if (poller.lost() && now < next_attempt[index]) {
      publish(index, poller.record_unpolled(now));
      continue;
    }
    const RequestResult result = poller.poll(link, axes[index]->requests());
    const hal::Timestamp done = clock.now();
    publish(index, poller.record(result, done));
    if (result.ok()) {
      reconnect.reset();
      axis_backoff[index].reset();
    } else if (poller.lost()) {
      next_attempt[index] = done + axis_backoff[index].next();
    }
    if (result.reopen) {
      disconnect(done, result.message);
      return;
    }
  }
  bool all_lost = true;
  for (const auto& poller : pollers) all_lost = all_lost && poller->lost();
  // Nobody answers: the port itself may be what is wrong (a dead TCP
  // connection, an adapter re-enumerated), so it is reopened.
  if (all_lost) disconnect(clock.now(), "no drive answers");
}

void ModbusBus::Impl::disconnect(hal::Timestamp now, const std::string& why) {
  link.close();
  next_connect = now + reconnect.next();
  {
    std::lock_guard lock(link_mutex);
    link_counters.connected = false;
    ++link_counters.disconnects;
    link_counters.last_error = why;
  }
  spdlog::warn("modbus {}: closed ({}); reopening", link.name(), why);
}

void ModbusBus::Impl::publish(std::size_t index, AxisHealth::Change change) {
  AxisPoller& poller = *pollers[index];
  ModbusAxis& axis = *axes[index];
  const bool was_faulted = axis.status().fault == hal::AxisFault::drive_fault;
  const modbus_detail::AxisRequests requests = axis.requests();
  const hal::AxisStatus status = poller.status(requests);
  axis.publish(status, requests.motion, poller.last_good_poll(), poller.counters());
  if (change == AxisHealth::Change::lost) {
    spdlog::error("modbus: communication lost: {}", status.fault_detail);
  } else if (change == AxisHealth::Change::recovered) {
    spdlog::info("modbus {}: communication restored", poller.where());
  }
  if (!was_faulted && status.fault == hal::AxisFault::drive_fault) {
    spdlog::error("modbus {}", status.fault_detail);
  }
}

ModbusBus::ModbusBus(ModbusBusConfig bus, std::vector<ModbusAxisConfig> axes,
                     const hal::Clock& clock) {
  check_settings(bus, axes);
  impl_ = std::make_unique<Impl>(std::move(bus), std::move(axes), clock);
}

ModbusBus::~ModbusBus() = default;

std::size_t ModbusBus::axis_count() const { return impl_->axes.size(); }

hal::Axis& ModbusBus::axis(std::size_t index) { return *impl_->axes.at(index); }

ModbusRequestCounters ModbusBus::counters(std::size_t axis_index) const {
  return impl_->axes.at(axis_index)->counters();
}

ModbusLinkCounters ModbusBus::link_counters() const {
  std::lock_guard lock(impl_->link_mutex);
  return impl_->link_counters;
}

}  // namespace firetrack::drivers
