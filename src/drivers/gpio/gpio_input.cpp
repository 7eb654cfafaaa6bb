#include "firetrack/drivers/gpio/gpio_input.hpp"

#include <utility>

#include "line_health.hpp"

namespace firetrack::drivers {

LineResult<GpioInput::OpenLine> GpioInput::open_line(const InputSpec& spec,
                                                     LineProvider& provider) {
  OpenLine opened;
  if (spec.catch_pulses) {
    LineResult<std::unique_ptr<EventLine>> line = provider.open_edge_input(spec.address, spec.bias);
    if (!line) return unexpected(line.error());
    opened.events = line.value().get();
    opened.line = std::move(line.value());
  } else {
    LineResult<std::unique_ptr<InputLine>> line = provider.open_input(spec.address, spec.bias);
    if (!line) return unexpected(line.error());
    opened.line = std::move(line.value());
  }
  return opened;
}

LineResult<std::unique_ptr<GpioInput>> GpioInput::open(InputSpec spec,
                                                       std::shared_ptr<LineProvider> provider,
                                                       const hal::Clock& clock) {
  LineResult<OpenLine> line = open_line(spec, *provider);
  if (!line) return unexpected(spec.role + ": " + line.error());
  return std::unique_ptr<GpioInput>(
      new GpioInput(std::move(spec), std::move(line.value()), std::move(provider), clock));
}

GpioInput::GpioInput(InputSpec spec, OpenLine line, std::shared_ptr<LineProvider> provider,
                     const hal::Clock& clock)
    : spec_(std::move(spec)),
      provider_(std::move(provider)),
      line_(std::move(line.line)),
      events_(line.events),
      health_(std::make_unique<LineHealth>(spec_.role, clock)) {}

GpioInput::~GpioInput() = default;

hal::InputReading GpioInput::fail(const std::string& reason) const {
  health_->failed(reason);
  // Closed, so that the next attempt reopens it: a vanished chip comes
  // back as a new device, and the old handle never works again.
  line_.reset();
  events_ = nullptr;
  health_->closed();
  return {false, false};
}

LineResult<bool> GpioInput::drain_edges() const {
  bool left_reported_level = false;
  for (int edge_count = 0; edge_count < kMaxEdgesPerRead; ++edge_count) {
    LineResult<bool> waiting = events_->wait_for_edge(hal::Duration::zero());
    if (!waiting) return unexpected(waiting.error());
    if (!waiting.value()) break;
    LineResult<LineEdge> edge = events_->read_edge();
    if (!edge) return unexpected(edge.error());
    const bool level_after_edge = edge.value() == LineEdge::rising;
    if (reported_ && level_after_edge != reported_high_) left_reported_level = true;
  }
  return left_reported_level;
}

hal::InputReading GpioInput::read() const {
  std::lock_guard lock(mutex_);
  if (!line_) {
    // Until the reopen is due, the reason of the failure stands.
    if (!health_->reopen_due()) return {false, false};
    LineResult<OpenLine> line = open_line(spec_, *provider_);
    if (!line) return fail(line.error());
    line_ = std::move(line.value().line);
    events_ = line.value().events;
    reported_ = false;  // edges from before the reopen are gone
  }
  bool left_reported_level = false;
  if (events_ != nullptr) {
    LineResult<bool> drained = drain_edges();
    if (!drained) return fail(drained.error());
    left_reported_level = drained.value();
  }
  LineResult<bool> level = line_->read_level();
  if (!level) return fail(level.error());
  health_->succeeded();
  bool high = level.value();
  // Left and back since the last read: report the other level once.
  if (reported_ && left_reported_level && high == reported_high_) high = !reported_high_;
  reported_ = true;
  reported_high_ = high;
  return {high, true};
}

std::string GpioInput::error() const {
  std::lock_guard lock(mutex_);
  return health_->reason();
}

}  // namespace firetrack::drivers
