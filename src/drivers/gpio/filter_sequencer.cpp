#include "firetrack/drivers/gpio/filter_sequencer.hpp"

#include <spdlog/spdlog.h>

#include <sstream>
#include <utility>

namespace firetrack::drivers {

namespace {

using hal::FilterPosition;

// A fault that repeats (a retry on every control cycle against a dead line)
// is logged again after this long only.
constexpr hal::Duration kFaultLogRepeat = std::chrono::seconds(10);

std::string seconds_text(double seconds_value) {
  std::ostringstream text;
  text.precision(3);
  text << seconds_value;
  return text.str();
}

FilterPosition other_end(FilterPosition position) {
  return position == FilterPosition::ir_in ? FilterPosition::visible : FilterPosition::ir_in;
}

}  // namespace

const char* to_string(FilterPosition position) {
  switch (position) {
    case FilterPosition::ir_in:
      return "ir_in";
    case FilterPosition::visible:
      return "visible";
    case FilterPosition::moving:
      return "moving";
    case FilterPosition::unknown:
      break;
  }
  return "unknown";
}

FilterSequencer::FilterSequencer(const FilterSettings& settings, FilterLines lines,
                                 hal::Timestamp now)
    : settings_(settings), lines_(std::move(lines)) {
  if (std::optional<std::string> error = motor_off()) {
    fail(*error, FilterPosition::unknown, now);
    return;
  }
  if (!has_limits()) return;
  LineResult<LimitReading> limits = read_limits();
  if (!limits) {
    fail(limits.error(), FilterPosition::unknown, now);
  } else if (limits.value().at_in && limits.value().at_out) {
    fail(both_limits_message(), FilterPosition::unknown, now);
  } else if (limits.value().at_in || limits.value().at_out) {
    status_.position = limits.value().at_in ? FilterPosition::ir_in : FilterPosition::visible;
    status_.settled_at = now;
  }
}

FilterSequencer::FilterSequencer(FilterSequencer&& other) noexcept
    : settings_(other.settings_),
      lines_(std::move(other.lines_)),
      status_(std::move(other.status_)),
      moving_(std::exchange(other.moving_, false)),
      target_(other.target_),
      move_started_(other.move_started_),
      last_fault_logged_(std::move(other.last_fault_logged_)),
      last_fault_logged_at_(other.last_fault_logged_at_) {}

FilterSequencer::~FilterSequencer() {
  if (moving_) shut_down();
}

bool FilterSequencer::has_limits() const { return lines_.limit_in && lines_.limit_out; }

std::string FilterSequencer::both_limits_message() const {
  return std::string("both limit switches read reached (the limit line reads ") +
         (settings_.limit_active_high ? "high" : "low") +
         " when reached: check the wiring and limit_active_level)";
}

LineResult<FilterSequencer::LimitReading> FilterSequencer::read_limits() {
  LineResult<bool> in = lines_.limit_in->read_level();
  if (!in) return unexpected("filter_limit_in: " + in.error());
  LineResult<bool> out = lines_.limit_out->read_level();
  if (!out) return unexpected("filter_limit_out: " + out.error());
  return LimitReading{in.value() == settings_.limit_active_high,
                      out.value() == settings_.limit_active_high};
}

FilterPosition FilterSequencer::position_during_move(const LimitReading& limits) const {
  const bool at_start = target_ == FilterPosition::ir_in ? limits.at_out : limits.at_in;
  return at_start ? other_end(target_) : FilterPosition::moving;
}

std::optional<std::string> FilterSequencer::drive_toward(FilterPosition target) {
  const bool level =
      target == FilterPosition::ir_in ? settings_.in_level_high : !settings_.in_level_high;
  if (settings_.drive == FilterDrive::select) {
    if (!lines_.select) return "filter_select: the line is not open";
    if (auto error = lines_.select->write_level(level)) return "filter_select: " + *error;
    return std::nullopt;
  }
  if (!lines_.direction || !lines_.enable) return "filter_direction or filter_enable is not open";
  // Reversing: stop before the direction changes under a running motor.
  if (moving_) {
    if (auto error = lines_.enable->write_level(false)) return "filter_enable: " + *error;
  }
  if (auto error = lines_.direction->write_level(level)) return "filter_direction: " + *error;
  if (auto error = lines_.enable->write_level(true)) return "filter_enable: " + *error;
  return std::nullopt;
}

std::optional<std::string> FilterSequencer::motor_off() {
  if (settings_.drive != FilterDrive::direction_enable || !lines_.enable) return std::nullopt;
  if (auto error = lines_.enable->write_level(false)) return "filter_enable: " + *error;
  return std::nullopt;
}

void FilterSequencer::arrive(hal::Timestamp at, bool already_there) {
  moving_ = false;
  status_.position = target_;
  if (!already_there) status_.settled_at = at;
  status_.fault.reset();
  if (std::optional<std::string> error = motor_off()) {
    status_.fault = std::string("reached ") + to_string(target_) +
                    ", but the motor could not be switched off: " + *error;
    log_fault(at);
  }
}

void FilterSequencer::fail(std::string reason, FilterPosition position, hal::Timestamp now) {
  moving_ = false;
  if (std::optional<std::string> error = motor_off()) {
    reason += "; and the motor could not be switched off: " + *error;
  }
  status_.position = position;
  status_.fault = std::move(reason);
  log_fault(now);
}

void FilterSequencer::log_fault(hal::Timestamp now) {
  if (*status_.fault == last_fault_logged_ && now - last_fault_logged_at_ < kFaultLogRepeat) {
    return;
  }
  spdlog::error("gpio filter: {}", *status_.fault);
  last_fault_logged_ = *status_.fault;
  last_fault_logged_at_ = now;
}

void FilterSequencer::request(FilterPosition target, hal::Timestamp now) {
  if (target != FilterPosition::ir_in && target != FilterPosition::visible) return;
  if (moving_ && target == target_) return;
  if (!moving_ && !status_.fault && status_.requested == target && status_.position == target) {
    return;
  }
  // Confirmed there before this request and not moved since: the frames
  // since settled_at stay good.
  const bool already_there = !moving_ && status_.position == target;
  status_.requested = target;
  target_ = target;
  move_started_ = now;
  std::optional<LimitReading> limits;
  if (has_limits()) {
    LineResult<LimitReading> reading = read_limits();
    if (!reading) return fail(reading.error(), FilterPosition::unknown, now);
    if (reading.value().at_in && reading.value().at_out) {
      return fail(both_limits_message(), FilterPosition::unknown, now);
    }
    limits = reading.value();
    const bool at_target = target == FilterPosition::ir_in ? limits->at_in : limits->at_out;
    if (at_target) {
      // The select line must hold the position all the same; a motor stays off.
      if (settings_.drive == FilterDrive::select) {
        if (auto error = drive_toward(target)) return fail(*error, FilterPosition::unknown, now);
      }
      return arrive(now, already_there);
    }
  }
  if (auto error = drive_toward(target)) return fail(*error, FilterPosition::unknown, now);
  moving_ = true;
  status_.position = limits ? position_during_move(*limits) : FilterPosition::moving;
}

void FilterSequencer::step(hal::Timestamp now) {
  if (!moving_) return;
  const hal::Duration elapsed = now - move_started_;
  if (!has_limits()) {
    const hal::Duration travel = hal::from_seconds(settings_.travel_s);
    if (elapsed >= travel) arrive(move_started_ + travel, false);
    return;
  }
  LineResult<LimitReading> reading = read_limits();
  if (!reading) return fail(reading.error(), FilterPosition::unknown, now);
  const LimitReading limits = reading.value();
  if (limits.at_in && limits.at_out) {
    return fail(both_limits_message(), FilterPosition::unknown, now);
  }
  if (target_ == FilterPosition::ir_in ? limits.at_in : limits.at_out) return arrive(now, false);
  const double allowed_s = settings_.travel_s + settings_.margin_s;
  if (elapsed > hal::from_seconds(allowed_s)) {
    const FilterPosition position = position_during_move(limits);
    const bool never_left = position != FilterPosition::moving;
    const std::string limit_role =
        target_ == FilterPosition::ir_in ? "filter_limit_in" : "filter_limit_out";
    return fail(std::string("did not reach ") + to_string(target_) + " within " +
                    seconds_text(allowed_s) + " s (travel_s + margin_s): " +
                    (never_left ? std::string("it never left ") + to_string(position)
                                : limit_role + " never read reached"),
                never_left ? position : FilterPosition::unknown, now);
  }
  status_.position = position_during_move(limits);
}

void FilterSequencer::shut_down() {
  const bool was_moving = moving_;
  moving_ = false;
  (void)motor_off();
  if (was_moving) status_.position = FilterPosition::unknown;
}

}  // namespace firetrack::drivers
