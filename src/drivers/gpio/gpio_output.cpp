#include "firetrack/drivers/gpio/gpio_output.hpp"

#include <utility>

#include "line_health.hpp"

namespace firetrack::drivers {

LineResult<std::unique_ptr<GpioOutput>> GpioOutput::open(OutputSpec spec,
                                                         std::shared_ptr<LineProvider> provider,
                                                         const hal::Clock& clock) {
  LineResult<std::unique_ptr<OutputLine>> line =
      provider->open_output(spec.address, spec.safe_high);
  if (!line) return unexpected(spec.role + ": " + line.error());
  return std::unique_ptr<GpioOutput>(
      new GpioOutput(std::move(spec), std::move(line.value()), std::move(provider), clock));
}

GpioOutput::GpioOutput(OutputSpec spec, std::unique_ptr<OutputLine> line,
                       std::shared_ptr<LineProvider> provider, const hal::Clock& clock)
    : spec_(std::move(spec)),
      provider_(std::move(provider)),
      line_(std::move(line)),
      health_(std::make_unique<LineHealth>(spec_.role, clock)) {}

GpioOutput::~GpioOutput() {
  std::lock_guard lock(mutex_);
  // Back to the safe level: a valve must not stay open after the daemon.
  if (line_) (void)line_->write_level(spec_.safe_high);
}

bool GpioOutput::write(bool high) {
  std::lock_guard lock(mutex_);
  if (!line_) {
    if (!health_->reopen_due()) return false;
    // Requested straight at the wanted level: the request is the write.
    LineResult<std::unique_ptr<OutputLine>> line = provider_->open_output(spec_.address, high);
    if (!line) {
      health_->failed(line.error());
      health_->closed();
      return false;
    }
    line_ = std::move(line.value());
    health_->succeeded();
    return true;
  }
  if (std::optional<std::string> error = line_->write_level(high)) {
    health_->failed(*error);
    line_.reset();
    health_->closed();
    return false;
  }
  health_->succeeded();
  return true;
}

std::string GpioOutput::error() const {
  std::lock_guard lock(mutex_);
  return health_->reason();
}

}  // namespace firetrack::drivers
