#pragma once
// The supervisor's transitions since start, numbered from 0, of which the
// most recent kCapacity are kept: a controller that runs for years, with
// an alarm line that chatters now and then, must not grow without bound.
// Readers that follow the log by number (the journal, the incident
// records, the live view's timeline) keep their place as the oldest go;
// each reads every cycle, and a cycle adds a handful at most.

#include <cstddef>
#include <deque>
#include <string>
#include <utility>

#include "firetrack/control/supervisor_state.hpp"
#include "firetrack/hal/clock.hpp"

namespace firetrack::control {

struct TransitionRecord {
  hal::Timestamp at;
  SupervisorState from;
  SupervisorState to;
  TransitionReason reason;
  std::string detail;
};

class TransitionLog {
 public:
  // About a thousand incidents' worth; a few hundred kB at most.
  static constexpr std::size_t kCapacity = 4096;

  void push(TransitionRecord record) {
    kept_.push_back(std::move(record));
    if (kept_.size() > kCapacity) {
      kept_.pop_front();
      ++first_;
    }
  }
  // How many were recorded since start: one past the newest's number.
  std::size_t size() const { return first_ + kept_.size(); }
  // The number of the oldest kept.
  std::size_t first() const { return first_; }
  bool empty() const { return kept_.empty(); }
  // By number, first() <= number < size().
  const TransitionRecord& operator[](std::size_t number) const { return kept_[number - first_]; }
  const TransitionRecord& back() const { return kept_.back(); }
  // The kept ones, oldest first.
  auto begin() const { return kept_.begin(); }
  auto end() const { return kept_.end(); }

 private:
  std::deque<TransitionRecord> kept_;
  std::size_t first_ = 0;
};

}  // namespace firetrack::control
