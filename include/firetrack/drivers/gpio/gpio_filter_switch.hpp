#pragma once
// The IR filter on GPIO as a hal::FilterSwitch. The move sequence
// (FilterSequencer) runs in a small thread of its own rather than on the
// control cycle's status() calls: the motor is switched off within a poll
// interval of the limit switch closing, and the travel timeout is enforced,
// however long the control loop waits for a camera frame or stalls.
//
// Thread safety: request() only leaves the target in a mailbox and wakes
// the thread; status() copies the snapshot the thread last published. Both
// take one mutex for a few copies, never across a line access, so neither
// waits on the GPIO chip. The snapshot's `requested` shows a request at once.

#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "firetrack/drivers/gpio/filter_sequencer.hpp"
#include "firetrack/hal/clock.hpp"
#include "firetrack/hal/filter_switch.hpp"

namespace firetrack::drivers {

class GpioFilterSwitch final : public hal::FilterSwitch {
 public:
  // `clock` outlives this. The thread samples the limit switches every
  // `poll_interval` during a move and sleeps while there is none.
  GpioFilterSwitch(FilterSequencer sequencer, const hal::Clock& clock, hal::Duration poll_interval);
  // Stops the thread, then switches the motor off.
  ~GpioFilterSwitch() override;
  GpioFilterSwitch(const GpioFilterSwitch&) = delete;
  GpioFilterSwitch& operator=(const GpioFilterSwitch&) = delete;

  void request(hal::FilterPosition position) override;
  hal::FilterStatus status() const override;

 private:
  void run();
  void publish(const hal::FilterStatus& status);

  const hal::Clock& clock_;
  hal::Duration poll_interval_;
  FilterSequencer sequencer_;  // the thread's alone once it runs

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<hal::FilterPosition> pending_;
  bool stopping_ = false;
  hal::FilterStatus published_;

  std::thread thread_;  // last: starts once everything above exists
};

}  // namespace firetrack::drivers
