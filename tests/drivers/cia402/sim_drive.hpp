#pragma once
// A simulated CiA 402 servo drive on the far end of a CAN file descriptor
// (a socketpair end, or a vcan socket): object dictionary with an SDO
// server, NMT, heartbeat producer, event-driven TPDO1 and RPDO1 by their
// mapping, the power state machine, profile position mode with a
// trapezoidal position loop, EMCY, and faults a test can inject.

#include <linux/can.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "firetrack/drivers/cia402/canopen.hpp"
#include "firetrack/drivers/cia402/power_state.hpp"
#include "sim_object_dictionary.hpp"
#include "sim_sdo_server.hpp"

namespace firetrack::drivers::cia402_sim {

struct SimDriveOptions {
  std::uint8_t node_id = 3;
  std::string device_name = "firetrack simulated CiA 402 servo drive";
  std::int32_t start_position_counts = 0;
  // RPDO1 and TPDO1 already mapped as the driver wants them (for
  // pdo_mapping = "preconfigured"); otherwise the CiA 402 defaults
  // (controlword only, statusword only).
  bool premapped = false;
};

// What a test looks at.
struct SimDriveState {
  cia402::PowerState power_state = cia402::PowerState::not_ready_to_switch_on;
  canopen::NmtState nmt_state = canopen::NmtState::boot_up;
  std::uint16_t statusword = 0;
  std::int32_t position_counts = 0;
  std::int32_t target_counts = 0;
  double velocity_counts_per_s = 0.0;
  std::int8_t mode_display = 0;
  int setpoints_accepted = 0;
  bool last_setpoint_immediate = false;
  std::uint32_t last_setpoint_velocity = 0;
  int fault_resets = 0;
  int profile_velocity_writes = 0;
  // The controlwords received by RPDO1, each change once (at most 512).
  std::vector<std::uint16_t> controlwords;
};

class SimDrive final : private SdoTarget {
 public:
  // Takes ownership of `fd`; sends its boot-up message and runs at once.
  SimDrive(int fd, SimDriveOptions options);
  ~SimDrive() override;
  SimDrive(const SimDrive&) = delete;
  SimDrive& operator=(const SimDrive&) = delete;

  SimDriveState state() const;
  template <typename Integer>
  Integer object(std::uint16_t index, std::uint8_t subindex) const {
    std::lock_guard lock(mutex_);
    return dictionary_.get<Integer>(index, subindex);
  }
  std::vector<std::uint32_t> client_aborts() const;

  // A drive fault: fault reaction (decelerating) then fault, with an EMCY
  // unless `send_emcy` is false; 0x603F holds the code. A fault reset works
  // only once the cause is cleared.
  void inject_fault(std::uint16_t error_code, std::uint8_t error_register,
                    std::array<std::uint8_t, 5> manufacturer, bool send_emcy = true);
  void clear_fault_cause();
  // Every SDO request on `index` is answered by this abort.
  void abort_sdo_on(std::uint16_t index, std::uint32_t abort_code);
  // Silent: nothing answered, nothing sent (as if unplugged).
  void set_silent(bool silent);
  // Only the heartbeat stops (PDOs and SDO go on).
  void stop_heartbeat(bool stopped);
  // No main voltage: "enable operation" is not obeyed.
  void refuse_operation(bool refuse);
  // New set-points are neither taken nor acknowledged.
  void ignore_setpoints(bool ignore);
  // The drive quick-stops on its own (its quick stop input).
  void quick_stop();
  // A restart: defaults back, boot-up message, pre-operational.
  void reboot();
  void send_frame(const can_frame& frame);
  void send_raw(const void* bytes, std::size_t size);
  void send_error_frame(canid_t error_class, std::uint8_t controller_status);

 private:
  void run();
  void reset_dictionary();
  void handle_frame(const can_frame& frame);
  void handle_nmt(const can_frame& frame);
  void handle_rpdo(const can_frame& frame);
  void apply_controlword(std::uint16_t controlword);
  void step(double dt_s);
  void produce(double now_s);
  void update_statusword();
  void emit(const can_frame& frame);
  void emergency(std::uint16_t code, std::uint8_t error_register,
                 std::array<std::uint8_t, 5> manufacturer);

  std::uint32_t read_object(std::uint16_t index, std::uint8_t subindex,
                            std::vector<std::uint8_t>& value) override;
  std::uint32_t write_object(std::uint16_t index, std::uint8_t subindex,
                             const std::vector<std::uint8_t>& value) override;
  std::uint32_t check_write(std::uint16_t index, std::uint8_t subindex,
                            const std::vector<std::uint8_t>& value);
  std::vector<std::uint8_t> pack(std::uint16_t mapping_index) const;
  std::size_t mapped_bytes(std::uint16_t mapping_index) const;

  const int fd_;
  const SimDriveOptions options_;
  mutable std::mutex mutex_;
  std::atomic<bool> stop_{false};
  ObjectDictionary dictionary_;
  SdoServer sdo_server_{*this};
  SimDriveState state_;
  double position_ = 0.0;  // counts, unrounded
  double velocity_ = 0.0;  // counts/s
  bool halted_ = false;
  bool acknowledge_ = false;
  std::uint16_t last_controlword_ = 0;
  bool fault_cause_ = false;
  std::uint16_t abort_index_ = 0;
  std::uint32_t abort_code_ = 0;
  bool silent_ = false;
  bool heartbeat_stopped_ = false;
  bool refuse_operation_ = false;
  bool ignore_setpoints_ = false;
  bool quick_stop_input_ = false;
  double last_heartbeat_s_ = 0.0;
  double last_tpdo_s_ = -1.0;
  std::vector<std::uint8_t> last_tpdo_data_;
  std::thread thread_;
};

}  // namespace firetrack::drivers::cia402_sim
