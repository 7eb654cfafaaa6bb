#pragma once
// A GPIO output as a hal::DigitalOut: drives the electrical level it is
// given (the control code applies the active level). Requested at its safe
// (initial) level and driven back to it on destruction. A failed write
// returns false, keeps the reason in error(), and the line is reopened, at
// most once a second, by a later write.

#include <memory>
#include <mutex>
#include <string>

#include "firetrack/drivers/gpio/line_provider.hpp"
#include "firetrack/hal/clock.hpp"
#include "firetrack/hal/digital_io.hpp"

namespace firetrack::drivers {

class LineHealth;

struct OutputSpec {
  std::string role;  // "valve", for messages and logs
  LineAddress address;
  bool safe_high = false;  // the initial level, and the level left on shutdown
};

class GpioOutput final : public hal::DigitalOut {
 public:
  // Opens the line at its safe level; the error names the role, chip and line.
  static LineResult<std::unique_ptr<GpioOutput>> open(OutputSpec spec,
                                                      std::shared_ptr<LineProvider> provider,
                                                      const hal::Clock& clock);
  ~GpioOutput() override;
  GpioOutput(const GpioOutput&) = delete;
  GpioOutput& operator=(const GpioOutput&) = delete;

  bool write(bool high) override;
  // Why the last write failed; empty while writes succeed.
  std::string error() const override;

 private:
  GpioOutput(OutputSpec spec, std::unique_ptr<OutputLine> line,
             std::shared_ptr<LineProvider> provider, const hal::Clock& clock);

  OutputSpec spec_;
  std::shared_ptr<LineProvider> provider_;
  mutable std::mutex mutex_;
  std::unique_ptr<OutputLine> line_;
  std::unique_ptr<LineHealth> health_;
};

}  // namespace firetrack::drivers
