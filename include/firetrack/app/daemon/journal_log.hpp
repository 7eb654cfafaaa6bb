#pragma once
// Logging for a systemd service: each line on stderr with the priority
// prefix journald reads ("<6>" for info, sd-daemon(3)), the same message
// repeated within a window counted instead of printed, and all of it on
// spdlog's own thread with a queue that drops the oldest message rather
// than make the control cycle wait.

#include <spdlog/sinks/base_sink.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <mutex>
#include <string>

#include "firetrack/app/daemon/daemon_config.hpp"

namespace firetrack::app {

class JournalSink final : public spdlog::sinks::base_sink<std::mutex> {
 public:
  using Clock = std::function<std::chrono::steady_clock::time_point()>;
  // `write` receives each finished line (prefix, message, newline).
  JournalSink(std::chrono::duration<double> repeat_window,
              std::function<void(const std::string&)> write, Clock clock);

  // Prints each message held back since it was last printed, once, with
  // how many times it came: at stop, so that the last of a run of failures
  // is never hidden by the repeat check.
  void report_held_back();

 protected:
  void sink_it_(const spdlog::details::log_msg& message) override;
  void flush_() override {}

 private:
  struct Seen {
    std::chrono::steady_clock::time_point printed_at;
    std::uint64_t held_back = 0;
    spdlog::level::level_enum level = spdlog::level::info;
  };
  void write_held_back();  // with mutex_ held
  std::chrono::duration<double> repeat_window_;
  std::function<void(const std::string&)> write_;
  Clock clock_;
  std::map<std::string, Seen, std::less<>> seen_;
};

// journald's priority for an spdlog level (sd-daemon.h's SD_ERR and so on).
int journal_priority(spdlog::level::level_enum level);

// Makes the journal sink on an asynchronous logger the default logger.
void start_journal_logging(const DaemonConfig& config);
// Writes out what is queued, then every message the repeat check held
// back, and stops the logger's thread.
void stop_journal_logging();

}  // namespace firetrack::app
