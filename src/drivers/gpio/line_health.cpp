#include "line_health.hpp"

#include <spdlog/spdlog.h>

#include <utility>

namespace firetrack::drivers {

LineHealth::LineHealth(std::string role, const hal::Clock& clock, LineRecoveryTiming timing)
    : role_(std::move(role)), clock_(clock), timing_(timing) {}

void LineHealth::failed(const std::string& reason) {
  const hal::Timestamp now = clock_.now();
  std::string record = role_ + ": " + reason;
  if (record != reason_) {
    spdlog::error("gpio {}", record);
    reason_ = std::move(record);
    last_logged_ = now;
    failures_since_log_ = 0;
    return;
  }
  ++failures_since_log_;
  if (now - last_logged_ >= timing_.log_repeat_interval) {
    spdlog::error("gpio {} (still failing: {} more failures since the last report)", reason_,
                  failures_since_log_);
    last_logged_ = now;
    failures_since_log_ = 0;
  }
}

void LineHealth::succeeded() {
  if (reason_.empty()) return;
  spdlog::info("gpio {}: working again", role_);
  reason_.clear();
  failures_since_log_ = 0;
}

void LineHealth::closed() { last_open_attempt_ = clock_.now(); }

bool LineHealth::reopen_due() {
  const hal::Timestamp now = clock_.now();
  if (now - last_open_attempt_ < timing_.reopen_interval) return false;
  last_open_attempt_ = now;
  return true;
}

}  // namespace firetrack::drivers
