#include "firetrack/drivers/cia402/profile_position.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "firetrack/drivers/cia402/power_state.hpp"

namespace firetrack::drivers::cia402 {

namespace {

std::string handshake_error(const char* what, hal::Duration timeout, std::uint16_t statusword) {
  char text[160];
  std::snprintf(text, sizeof text, "%s within %lld ms (statusword 0x%04X)", what,
                static_cast<long long>(timeout / std::chrono::milliseconds(1)), statusword);
  return text;
}

}  // namespace

ProfilePositionMotion::ProfilePositionMotion(hal::Duration handshake_timeout)
    : handshake_timeout_(handshake_timeout) {}

void ProfilePositionMotion::hold(std::int32_t actual_counts) {
  kind_ = MotionRequest::Kind::hold;
  phase_ = Phase::idle;
  queued_.reset();
  requested_.reset();
  followed_.reset();
  sent_target_counts_ = actual_counts;
}

void ProfilePositionMotion::command(const MotionRequest& request, std::int32_t actual_counts) {
  switch (request.kind) {
    case MotionRequest::Kind::hold:
      hold(actual_counts);
      return;
    case MotionRequest::Kind::halt:
      kind_ = MotionRequest::Kind::halt;
      queued_.reset();
      followed_.reset();
      return;
    case MotionRequest::Kind::move: {
      const Setpoint setpoint{request.target_counts,
                              std::max<std::uint32_t>(1, request.speed_counts_per_s)};
      const bool same = kind_ == MotionRequest::Kind::move && followed_ &&
                        followed_->target_counts == setpoint.target_counts &&
                        followed_->velocity_counts_per_s == setpoint.velocity_counts_per_s;
      if (same) return;
      kind_ = MotionRequest::Kind::move;
      queued_ = setpoint;
      followed_ = setpoint;
      return;
    }
  }
}

void ProfilePositionMotion::start_request(const Setpoint& setpoint, hal::Timestamp now) {
  requested_ = setpoint;
  sent_target_counts_ = setpoint.target_counts;
  phase_ = Phase::requesting;
  phase_deadline_ = now + handshake_timeout_;
}

std::optional<std::string> ProfilePositionMotion::update(std::uint16_t statusword,
                                                         hal::Timestamp now) {
  const bool acknowledged = statusword & statusword::kSetpointAcknowledge;
  if (phase_ == Phase::requesting) {
    if (acknowledged) {
      phase_ = Phase::releasing;
      phase_deadline_ = now + handshake_timeout_;
    } else if (now > phase_deadline_) {
      phase_ = Phase::idle;
      requested_.reset();
      return handshake_error("the drive did not acknowledge a new set-point", handshake_timeout_,
                             statusword);
    }
  }
  if (phase_ == Phase::releasing) {
    if (!acknowledged) {
      phase_ = Phase::idle;
      requested_.reset();
    } else if (now > phase_deadline_) {
      phase_ = Phase::idle;
      requested_.reset();
      return handshake_error("the drive did not withdraw its set-point acknowledge",
                             handshake_timeout_, statusword);
    }
  }
  if (phase_ == Phase::idle && queued_ && kind_ != MotionRequest::Kind::halt) {
    start_request(*queued_, now);
    queued_.reset();
  }
  return std::nullopt;
}

std::uint16_t ProfilePositionMotion::controlword_bits() const {
  std::uint16_t bits = controlword::kChangeSetImmediately;
  if (phase_ == Phase::requesting) bits |= controlword::kNewSetpoint;
  if (kind_ == MotionRequest::Kind::halt) bits |= controlword::kHalt;
  return bits;
}

std::optional<Setpoint> ProfilePositionMotion::requesting() const {
  if (phase_ != Phase::requesting) return std::nullopt;
  return requested_;
}

std::optional<std::int32_t> ProfilePositionMotion::move_target() const {
  if (kind_ != MotionRequest::Kind::move || !followed_) return std::nullopt;
  return followed_->target_counts;
}

bool ProfilePositionMotion::settled(std::uint16_t statusword, std::int32_t actual_counts,
                                    std::uint32_t tolerance_counts, bool standstill) const {
  if (!standstill) return false;
  if (!(statusword & statusword::kTargetReached)) return false;
  if (kind_ != MotionRequest::Kind::move) return true;
  if (queued_ || phase_ != Phase::idle || !followed_) return false;
  const std::int64_t error = std::int64_t{followed_->target_counts} - actual_counts;
  return std::abs(error) <= std::int64_t{tolerance_counts};
}

}  // namespace firetrack::drivers::cia402
