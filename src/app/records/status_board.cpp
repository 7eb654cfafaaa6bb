#include "status_board.hpp"

#include <spdlog/spdlog.h>

namespace firetrack::app::records::detail {

void StatusBoard::write_failed(const std::string& text) {
  write_errors.fetch_add(1, std::memory_order_relaxed);
  problem(text);
}

void StatusBoard::problem(const std::string& text) {
  {
    const std::lock_guard lock(text_mutex_);
    last_error_ = text;
  }
  log(text);
}

void StatusBoard::set_current_folder(const std::string& name) {
  const std::lock_guard lock(text_mutex_);
  current_folder_ = name;
}

IncidentLogStatus StatusBoard::read() const {
  IncidentLogStatus status;
  status.events_written = events_written.load(std::memory_order_relaxed);
  status.events_dropped = events_dropped.load(std::memory_order_relaxed);
  status.snapshots_written = snapshots_written.load(std::memory_order_relaxed);
  status.snapshots_dropped = snapshots_dropped.load(std::memory_order_relaxed);
  status.write_errors = write_errors.load(std::memory_order_relaxed);
  status.calls_outside_incident = calls_outside_incident.load(std::memory_order_relaxed);
  const std::lock_guard lock(text_mutex_);
  status.last_error = last_error_;
  status.current_folder = current_folder_;
  return status;
}

// Only the writer threads get here: the log's own lock never touches the
// control thread.
void StatusBoard::log(const std::string& text) {
  const std::lock_guard lock(log_mutex_);
  const auto held_back = log_throttle_.allow(std::chrono::steady_clock::now());
  if (!held_back) return;
  if (*held_back > 0) {
    spdlog::warn("incident records: {} ({} more problems since the last message)", text,
                 *held_back);
  } else {
    spdlog::warn("incident records: {}", text);
  }
}

}  // namespace firetrack::app::records::detail
