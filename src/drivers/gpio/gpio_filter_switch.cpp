#include "firetrack/drivers/gpio/gpio_filter_switch.hpp"

#include <spdlog/spdlog.h>

#include <exception>
#include <utility>

namespace firetrack::drivers {

GpioFilterSwitch::GpioFilterSwitch(FilterSequencer sequencer, const hal::Clock& clock,
                                   hal::Duration poll_interval)
    : clock_(clock),
      poll_interval_(poll_interval),
      sequencer_(std::move(sequencer)),
      published_(sequencer_.status()),
      thread_([this] { run(); }) {}

GpioFilterSwitch::~GpioFilterSwitch() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
  sequencer_.shut_down();
}

void GpioFilterSwitch::request(hal::FilterPosition position) {
  if (position != hal::FilterPosition::ir_in && position != hal::FilterPosition::visible) return;
  {
    std::lock_guard lock(mutex_);
    pending_ = position;
    published_.requested = position;
  }
  wake_.notify_all();
}

hal::FilterStatus GpioFilterSwitch::status() const {
  std::lock_guard lock(mutex_);
  return published_;
}

void GpioFilterSwitch::publish(const hal::FilterStatus& status) {
  // Called with mutex_ held. A request that came in meanwhile stays shown.
  const hal::FilterPosition requested = published_.requested;
  published_ = status;
  if (pending_) published_.requested = requested;
}

void GpioFilterSwitch::run() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    const std::optional<hal::FilterPosition> request = std::exchange(pending_, std::nullopt);
    lock.unlock();
    hal::FilterStatus status;
    bool moving = false;
    try {
      const hal::Timestamp now = clock_.now();
      if (request) sequencer_.request(*request, now);
      sequencer_.step(now);
      status = sequencer_.status();
      moving = sequencer_.moving();
    } catch (const std::exception& error) {
      // The lines report failures as values; this is a last guard that
      // keeps the thread (and the process) alive and the failure visible.
      sequencer_.shut_down();
      status = sequencer_.status();
      status.fault = std::string("internal error in the filter thread: ") + error.what();
      spdlog::error("gpio filter: {}", *status.fault);
    }
    lock.lock();
    publish(status);
    if (pending_ || stopping_) continue;
    if (moving) {
      wake_.wait_for(lock, poll_interval_);
    } else {
      wake_.wait(lock, [this] { return pending_.has_value() || stopping_; });
    }
  }
}

}  // namespace firetrack::drivers
