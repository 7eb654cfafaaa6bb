#pragma once
// A digital input as the supervisor reads it: the configured active level
// applied, and a change accepted only once it has lasted the debounce time.

#include <optional>

#include "firetrack/control/control_config.hpp"
#include "firetrack/hal/clock.hpp"
#include "firetrack/hal/digital_io.hpp"

namespace firetrack::control {

class DebouncedInput {
 public:
  // `unreadable_means_active`: what an unreadable line counts as (true for
  // the e-stop: a line that cannot be read must stop the robot).
  DebouncedInput(const InputWiring& wiring, bool unreadable_means_active);

  // Feeds one reading; returns the debounced state.
  bool update(const hal::InputReading& reading, hal::Timestamp now);
  bool active() const { return active_; }
  // When the debounced state last changed.
  hal::Timestamp changed_at() const { return changed_at_; }
  // The raw level as last read, before any debounce: for what must react
  // at once and can only make things safer (aborting test shots).
  bool raw_active() const { return initialised_ && candidate_; }
  // Since when the raw level has been inactive, before any debounce: how
  // long a signal has really been missing. Empty while it reads active.
  std::optional<hal::Timestamp> inactive_since() const {
    if (!initialised_ || candidate_) return std::nullopt;
    return candidate_since_;
  }

 private:
  InputWiring wiring_;
  bool unreadable_means_active_;
  bool active_ = false;
  bool candidate_ = false;
  bool initialised_ = false;
  hal::Timestamp candidate_since_;
  hal::Timestamp changed_at_;
};

}  // namespace firetrack::control
