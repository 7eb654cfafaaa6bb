#pragma once
// Motion in profile position mode (0x6060 = 1), in the drive's units
// (counts, counts/s): the new-set-point handshake (controlword bit 4 up,
// statusword bit 12 acknowledges, bit 4 down, bit 12 falls), "change set
// immediately" (bit 5) so that a new target replaces the one in progress,
// halt (bit 8). Pure logic: the bus thread feeds it statuswords and sends
// what it asks for.

#include <cstdint>
#include <optional>
#include <string>

#include "firetrack/hal/clock.hpp"

namespace firetrack::drivers::cia402 {

struct MotionRequest {
  enum class Kind { hold, move, halt };
  Kind kind = Kind::hold;
  std::int32_t target_counts = 0;        // move
  std::uint32_t speed_counts_per_s = 0;  // move (at least 1)
};

struct Setpoint {
  std::int32_t target_counts = 0;
  std::uint32_t velocity_counts_per_s = 0;  // the profile velocity (0x6081) it needs
};

class ProfilePositionMotion {
 public:
  // `handshake_timeout` bounds each half of the handshake.
  explicit ProfilePositionMotion(hal::Duration handshake_timeout);

  // Enabled afresh, or after a fault: hold where the drive stands and forget
  // any handshake in progress.
  void hold(std::int32_t actual_counts);
  // The latest command; it replaces the one in progress. A move to the
  // target already being followed, at the same speed, changes nothing.
  void command(const MotionRequest& request, std::int32_t actual_counts);
  // One cycle with the latest statusword. Returns what went wrong when the
  // drive does not answer the handshake in time.
  std::optional<std::string> update(std::uint16_t statusword, hal::Timestamp now);

  // What RPDO1 carries: the motion bits of the controlword (4, 5, 8) and the target.
  std::uint16_t controlword_bits() const;
  std::int32_t target_counts() const { return sent_target_counts_; }
  // The set-point while bit 4 is up: its profile velocity must be in the
  // drive before that RPDO goes out.
  std::optional<Setpoint> requesting() const;

  MotionRequest::Kind kind() const { return kind_; }
  // The set-point a move follows (latest, acknowledged or not); nullopt
  // while holding or halted.
  std::optional<std::int32_t> move_target() const;
  // The move (or halt) has finished: statusword bit 10 (target reached),
  // the handshake is over, within `tolerance_counts` of a move's target and
  // at standstill.
  bool settled(std::uint16_t statusword, std::int32_t actual_counts, std::uint32_t tolerance_counts,
               bool standstill) const;

 private:
  enum class Phase { idle, requesting, releasing };
  void start_request(const Setpoint& setpoint, hal::Timestamp now);
  hal::Duration handshake_timeout_;
  MotionRequest::Kind kind_ = MotionRequest::Kind::hold;
  Phase phase_ = Phase::idle;
  hal::Timestamp phase_deadline_{};
  std::optional<Setpoint> queued_;     // waits for the handshake to be free
  std::optional<Setpoint> requested_;  // in the handshake now
  std::optional<Setpoint> followed_;   // the latest set-point for a move
  std::int32_t sent_target_counts_ = 0;
};

}  // namespace firetrack::drivers::cia402
