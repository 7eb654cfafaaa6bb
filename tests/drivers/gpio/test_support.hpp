#pragma once
// The clock the tests set (safe to read from the filter's thread), a
// bounded wait for a condition, and a capture of what the driver logs.

#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <thread>

#include "firetrack/hal/clock.hpp"
#include "test_clocks.hpp"

namespace firetrack::drivers::testing {

using testing_support::ManualClock;

// Polls `condition` until it holds or a generous deadline passes; the
// result says which, so that a test fails instead of hanging.
template <typename Condition>
bool eventually(Condition condition,
                std::chrono::steady_clock::duration deadline = std::chrono::seconds(5)) {
  const auto give_up_at = std::chrono::steady_clock::now() + deadline;
  while (std::chrono::steady_clock::now() < give_up_at) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return condition();
}

// Routes spdlog's default logger into memory for the test's lifetime.
class LogCapture {
 public:
  LogCapture()
      : previous_(spdlog::default_logger()),
        sink_(std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(256)) {
    sink_->set_pattern("%l %v");
    spdlog::set_default_logger(std::make_shared<spdlog::logger>("gpio-test", sink_));
  }
  ~LogCapture() { spdlog::set_default_logger(previous_); }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

  // How many messages contain `text`.
  long count(std::string_view text) const {
    const auto messages = sink_->last_formatted();
    return std::count_if(messages.begin(), messages.end(), [text](const std::string& message) {
      return message.find(text) != std::string::npos;
    });
  }

 private:
  std::shared_ptr<spdlog::logger> previous_;
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink_;
};

}  // namespace firetrack::drivers::testing
