#pragma once
// One joint driven by a CiA 402 servo drive over CANopen. The hal::Axis
// methods only fill a latest-command mailbox and read a status snapshot;
// the axis's own bus thread owns the transport, sets the drive up (SDO),
// runs the power state machine one transition at a time, exchanges PDOs,
// watches the heartbeat and the bus, and publishes the status.

#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "firetrack/common/expected.hpp"
#include "firetrack/drivers/cia402/can_transport.hpp"
#include "firetrack/drivers/cia402/cia402_config.hpp"
#include "firetrack/hal/axis.hpp"
#include "firetrack/hal/clock.hpp"

namespace firetrack::drivers {

// For commissioning and the record, beyond what hal::AxisStatus carries.
struct Cia402Diagnostics {
  bool set_up = false;            // the set-up sequence completed
  std::string setup_error;        // why the last set-up failed
  std::string device_name;        // 0x1008
  std::uint32_t device_type = 0;  // 0x1000
  std::string power_state;        // e.g. "operation enabled"
  std::uint16_t statusword = 0;
  std::string last_emergency;  // the last EMCY, decoded
  std::uint64_t malformed_frames = 0;
};

class AxisBus;
struct AxisShared;
struct AxisMotionCommand;

class Cia402Axis final : public hal::Axis {
 public:
  // Starts the bus thread on `transport` (a SocketCAN socket filtered for
  // this node, or a socketpair in the tests); the set-up begins at once.
  // Every deadline (cycle, heartbeat, SDO, transitions) and time stamp is on
  // `clock`, which outlives the axis; the thread still waits on the OS, so
  // a clock that stood still would let no timeout expire.
  Cia402Axis(const Cia402AxisConfig& config, CanTransport transport, const hal::Clock& clock);
  // Halts, switches the power stage off, puts the node in pre-operational
  // and stops the thread (bounded by the state transition timeout).
  ~Cia402Axis() override;
  Cia402Axis(const Cia402Axis&) = delete;
  Cia402Axis& operator=(const Cia402Axis&) = delete;

  void enable() override;
  void disable() override;
  void move_to(double position_deg, double speed_dps) override;
  void halt() override;
  // Clears a drive fault (rising edge of controlword bit 7), a communication
  // fault or a failed set-up (by running the set-up again), and a latched
  // fault (a transition or handshake that timed out, the drive leaving
  // operation enabled on its own).
  void reset_fault() override;
  hal::AxisStatus status() const override;

  Cia402Diagnostics diagnostics() const;

 private:
  void run_bus();
  void command(const AxisMotionCommand& motion);
  void reject(const char* what);

  const Cia402AxisConfig config_;
  const hal::Clock& clock_;
  std::unique_ptr<AxisShared> shared_;
  std::unique_ptr<CanTransport> transport_;
  std::unique_ptr<AxisBus> bus_;
  std::thread thread_;
};

// Opens SocketCAN on config.interface (filtered for the node) and starts the
// axis; the error names the interface and what failed.
Expected<std::unique_ptr<Cia402Axis>, std::string> open_cia402_axis(const Cia402AxisConfig& config,
                                                                    const hal::Clock& clock);

}  // namespace firetrack::drivers
