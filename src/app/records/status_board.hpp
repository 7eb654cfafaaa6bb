#pragma once
// The counters and texts behind IncidentLog::status(), shared by the
// control thread (counters only, and the folder name at the start and end
// of an incident) and the two writer threads. Failures are logged here,
// at most one line every few seconds.

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "firetrack/app/records/incident_log.hpp"
#include "firetrack/common/log_throttle.hpp"

namespace firetrack::app::records::detail {

class StatusBoard {
 public:
  std::atomic<std::uint64_t> events_written{0};
  std::atomic<std::uint64_t> events_dropped{0};
  std::atomic<std::uint64_t> snapshots_written{0};
  std::atomic<std::uint64_t> snapshots_dropped{0};
  std::atomic<std::uint64_t> write_errors{0};
  std::atomic<std::uint64_t> calls_outside_incident{0};

  // A failed file operation: counted, kept as last_error, logged.
  void write_failed(const std::string& text);
  // Not a file operation's failure (no room for a snapshot, a bad image):
  // kept as last_error and logged, not counted as a write error.
  void problem(const std::string& text);
  void set_current_folder(const std::string& name);
  IncidentLogStatus read() const;

 private:
  void log(const std::string& text);

  mutable std::mutex text_mutex_;
  std::string last_error_;
  std::string current_folder_;
  std::mutex log_mutex_;
  LogThrottle log_throttle_{std::chrono::seconds(5)};
};

}  // namespace firetrack::app::records::detail
