#include "firetrack/drivers/gpio/libgpiod_line_provider.hpp"

#include <cerrno>
#include <gpiod.hpp>
#include <system_error>
#include <utility>

namespace firetrack::drivers {

namespace {

// Why a libgpiod call failed, in the words an integrator acts on.
std::string reason(const std::exception& error) {
  if (const auto* system = dynamic_cast<const std::system_error*>(&error)) {
    switch (system->code().value()) {
      case ENOENT:
        return "not found";
      case EACCES:
      case EPERM:
        return "permission denied (the service user needs read-write access to /dev/gpiochip*)";
      case ENODEV:
      case ENXIO:
        return "the device is gone (" + std::string(system->what()) + ")";
      default:
        break;
    }
  }
  return error.what();
}

std::bitset<32> bias_flags(LineBias bias) {
  switch (bias) {
    case LineBias::as_is:
      break;
    case LineBias::disabled:
      return gpiod::line_request::FLAG_BIAS_DISABLE;
    case LineBias::pull_up:
      return gpiod::line_request::FLAG_BIAS_PULL_UP;
    case LineBias::pull_down:
      return gpiod::line_request::FLAG_BIAS_PULL_DOWN;
  }
  return {};
}

// The chip opened and the line found on it, not yet requested.
LineResult<gpiod::line> find_line(const LineAddress& address) {
  gpiod::chip chip;
  try {
    chip.open(address.chip, gpiod::chip::OPEN_LOOKUP);
  } catch (const std::exception& error) {
    return unexpected("chip '" + address.chip + "' cannot be opened: " + reason(error));
  }
  try {
    if (const auto* name = std::get_if<std::string>(&address.line)) {
      gpiod::line line = chip.find_line(*name);
      if (!line) {
        return unexpected(describe(address) + " not found (gpioinfo " + address.chip +
                          " lists the chip's line names)");
      }
      return line;
    }
    const unsigned int offset = std::get<unsigned int>(address.line);
    const unsigned int line_count = chip.num_lines();
    if (offset >= line_count) {
      return unexpected(describe(address) + " does not exist: the chip has " +
                        std::to_string(line_count) + " lines");
    }
    return chip.get_line(offset);
  } catch (const std::exception& error) {
    return unexpected(describe(address) + " cannot be looked up: " + reason(error));
  }
}

// Requests `line`; the error names who holds it where it is busy.
std::optional<std::string> request(gpiod::line& line, const LineAddress& address,
                                   const gpiod::line_request& config, int initial_value) {
  try {
    line.request(config, initial_value);
    return std::nullopt;
  } catch (const std::system_error& error) {
    if (error.code().value() == EBUSY) {
      std::string holder;
      try {
        holder = line.consumer();
      } catch (const std::exception&) {
      }
      return describe(address) + " is busy: already used" +
             (holder.empty() ? std::string() : " by '" + holder + "'");
    }
    return describe(address) + " cannot be requested: " + reason(error);
  } catch (const std::exception& error) {
    return describe(address) + " cannot be requested: " + reason(error);
  }
}

void release(gpiod::line& line) noexcept {
  try {
    if (line && line.is_requested()) line.release();
  } catch (const std::exception&) {
    // The chip is gone: closing it released the line already.
  }
}

class LibgpiodInput final : public EventLine {
 public:
  LibgpiodInput(gpiod::line line, LineAddress address)
      : line_(std::move(line)), description_(describe(address)) {}
  ~LibgpiodInput() override { release(line_); }
  LibgpiodInput(const LibgpiodInput&) = delete;
  LibgpiodInput& operator=(const LibgpiodInput&) = delete;

  LineResult<bool> read_level() override {
    try {
      return line_.get_value() != 0;
    } catch (const std::exception& error) {
      return unexpected(description_ + ": read failed: " + reason(error));
    }
  }

  LineResult<bool> wait_for_edge(hal::Duration timeout) override {
    try {
      return line_.event_wait(timeout);
    } catch (const std::exception& error) {
      return unexpected(description_ + ": waiting for edges failed: " + reason(error));
    }
  }

  LineResult<LineEdge> read_edge() override {
    try {
      const gpiod::line_event event = line_.event_read();
      return event.event_type == gpiod::line_event::RISING_EDGE ? LineEdge::rising
                                                                : LineEdge::falling;
    } catch (const std::exception& error) {
      return unexpected(description_ + ": reading an edge failed: " + reason(error));
    }
  }

 private:
  gpiod::line line_;
  std::string description_;
};

class LibgpiodOutput final : public OutputLine {
 public:
  LibgpiodOutput(gpiod::line line, LineAddress address)
      : line_(std::move(line)), description_(describe(address)) {}
  ~LibgpiodOutput() override { release(line_); }
  LibgpiodOutput(const LibgpiodOutput&) = delete;
  LibgpiodOutput& operator=(const LibgpiodOutput&) = delete;

  std::optional<std::string> write_level(bool high) override {
    try {
      line_.set_value(high ? 1 : 0);
      return std::nullopt;
    } catch (const std::exception& error) {
      return description_ + ": write failed: " + reason(error);
    }
  }

 private:
  gpiod::line line_;
  std::string description_;
};

template <typename Line>
LineResult<std::unique_ptr<Line>> open_input_line(const LineAddress& address, LineBias bias,
                                                  const std::string& consumer, int request_type) {
  LineResult<gpiod::line> found = find_line(address);
  if (!found) return unexpected(found.error());
  gpiod::line line = found.value();
  // No ACTIVE_LOW flag: levels stay electrical (hal/digital_io.hpp).
  const gpiod::line_request config{consumer, request_type, bias_flags(bias)};
  if (auto error = request(line, address, config, 0)) return unexpected(*error);
  return std::unique_ptr<Line>(new LibgpiodInput(std::move(line), address));
}

}  // namespace

LibgpiodLineProvider::LibgpiodLineProvider(std::string consumer) : consumer_(std::move(consumer)) {}

LineResult<std::unique_ptr<InputLine>> LibgpiodLineProvider::open_input(const LineAddress& address,
                                                                        LineBias bias) {
  return open_input_line<InputLine>(address, bias, consumer_, gpiod::line_request::DIRECTION_INPUT);
}

LineResult<std::unique_ptr<EventLine>> LibgpiodLineProvider::open_edge_input(
    const LineAddress& address, LineBias bias) {
  return open_input_line<EventLine>(address, bias, consumer_,
                                    gpiod::line_request::EVENT_BOTH_EDGES);
}

LineResult<std::unique_ptr<OutputLine>> LibgpiodLineProvider::open_output(
    const LineAddress& address, bool initial_high) {
  LineResult<gpiod::line> found = find_line(address);
  if (!found) return unexpected(found.error());
  gpiod::line line = found.value();
  const gpiod::line_request config{consumer_, gpiod::line_request::DIRECTION_OUTPUT, {}};
  if (auto error = request(line, address, config, initial_high ? 1 : 0)) return unexpected(*error);
  return std::unique_ptr<OutputLine>(new LibgpiodOutput(std::move(line), address));
}

}  // namespace firetrack::drivers
