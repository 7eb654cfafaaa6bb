#pragma once
// A GPIO input as a hal::DigitalIn: the electrical level, never inverted
// (the control code applies the active level and the debounce). A line that
// cannot be read gives readable = false, with the reason kept in error(),
// and is reopened at most once a second until it works again.
//
// With catch_pulses (the fire-alarm relay) the line is requested with
// events on both edges and read() first drains the waiting edges without
// blocking: where the line left the level reported last and is back at it
// by the time of this read, read() reports the other level once, and the
// next read() the current one. A pulse between two reads is not lost.

#include <memory>
#include <mutex>
#include <string>

#include "firetrack/drivers/gpio/line_provider.hpp"
#include "firetrack/hal/clock.hpp"
#include "firetrack/hal/digital_io.hpp"

namespace firetrack::drivers {

class LineHealth;

struct InputSpec {
  std::string role;  // "fire_alarm", for messages and logs
  LineAddress address;
  LineBias bias = LineBias::as_is;
  bool catch_pulses = false;
};

class GpioInput final : public hal::DigitalIn {
 public:
  // Opens the line (with edge events where catch_pulses); the error names
  // the role, chip and line. `provider` reopens it after a failure; `clock`
  // (for the reopen and log intervals) outlives the input.
  static LineResult<std::unique_ptr<GpioInput>> open(InputSpec spec,
                                                     std::shared_ptr<LineProvider> provider,
                                                     const hal::Clock& clock);
  ~GpioInput() override;
  GpioInput(const GpioInput&) = delete;
  GpioInput& operator=(const GpioInput&) = delete;

  hal::InputReading read() const override;
  // Why the line is unreadable ("fire_alarm: gpiochip0 line 4: read failed:
  // ..."); empty while it reads.
  std::string error() const override;

  // Edges drained by one read() at most: a chattering line cannot hold up
  // the control cycle; the rest wait for the next read.
  static constexpr int kMaxEdgesPerRead = 64;

 private:
  struct OpenLine {
    std::unique_ptr<InputLine> line;
    EventLine* events = nullptr;  // the same line, where catch_pulses
  };
  static LineResult<OpenLine> open_line(const InputSpec& spec, LineProvider& provider);
  GpioInput(InputSpec spec, OpenLine line, std::shared_ptr<LineProvider> provider,
            const hal::Clock& clock);
  // Whether the line left the level reported last, by the edges waiting.
  LineResult<bool> drain_edges() const;
  hal::InputReading fail(const std::string& reason) const;

  InputSpec spec_;
  std::shared_ptr<LineProvider> provider_;
  mutable std::mutex mutex_;
  mutable std::unique_ptr<InputLine> line_;
  mutable EventLine* events_ = nullptr;  // line_ as an EventLine where catch_pulses
  mutable std::unique_ptr<LineHealth> health_;
  mutable bool reported_ = false;  // a level has been reported since the line was opened
  mutable bool reported_high_ = false;
};

}  // namespace firetrack::drivers
