#include "firetrack/control/debounced_input.hpp"

namespace firetrack::control {

DebouncedInput::DebouncedInput(const InputWiring& wiring, bool unreadable_means_active)
    : wiring_(wiring), unreadable_means_active_(unreadable_means_active) {}

bool DebouncedInput::update(const hal::InputReading& reading, hal::Timestamp now) {
  const bool level_active =
      reading.readable ? reading.high == wiring_.active_high : unreadable_means_active_;
  if (!initialised_) {
    // The first reading is taken as it is: there is no earlier state to hold.
    initialised_ = true;
    active_ = candidate_ = level_active;
    candidate_since_ = changed_at_ = now;
    return active_;
  }
  if (level_active != candidate_) {
    candidate_ = level_active;
    candidate_since_ = now;
  }
  if (candidate_ != active_ && now - candidate_since_ >= hal::from_seconds(wiring_.debounce_s)) {
    active_ = candidate_;
    changed_at_ = now;
  }
  return active_;
}

}  // namespace firetrack::control
