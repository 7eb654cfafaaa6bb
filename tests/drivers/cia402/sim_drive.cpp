#include "sim_drive.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace firetrack::drivers::cia402_sim {

namespace {

using canopen::NmtState;
using cia402::PowerState;

constexpr std::uint32_t kInvalid = 0x80000000u;

can_frame frame_of(canid_t id, const std::vector<std::uint8_t>& data) {
  can_frame frame{};
  frame.can_id = id;
  frame.len = static_cast<std::uint8_t>(std::min<std::size_t>(data.size(), 8));
  std::copy_n(data.begin(), frame.len, frame.data);
  return frame;
}

std::uint16_t base_statusword(PowerState state) {
  switch (state) {
    case PowerState::not_ready_to_switch_on:
      return 0x0000;
    case PowerState::switch_on_disabled:
      return 0x0040;
    case PowerState::ready_to_switch_on:
      return 0x0021;
    case PowerState::switched_on:
      return 0x0023;
    case PowerState::operation_enabled:
      return 0x0027;
    case PowerState::quick_stop_active:
      return 0x0007;
    case PowerState::fault_reaction_active:
      return 0x000F;
    case PowerState::fault:
      return 0x0008;
    case PowerState::unknown:
      break;
  }
  return 0;
}

void decelerate(double& velocity, double rate, double dt_s) {
  const double step = rate * dt_s;
  velocity = std::abs(velocity) <= step ? 0.0 : velocity - std::copysign(step, velocity);
}

}  // namespace

SimDrive::SimDrive(int fd, SimDriveOptions options) : fd_(fd), options_(std::move(options)) {
  const int flags = ::fcntl(fd_, F_GETFL);
  ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
  position_ = options_.start_position_counts;
  state_.position_counts = state_.target_counts = options_.start_position_counts;
  reset_dictionary();
  thread_ = std::thread([this] { run(); });
}

SimDrive::~SimDrive() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  ::close(fd_);
}

void SimDrive::reset_dictionary() {
  const std::uint8_t node = options_.node_id;
  const bool premapped = options_.premapped;
  ObjectDictionary& od = dictionary_;
  od = ObjectDictionary{};
  od.define<std::uint32_t>(0x1000, 0, 0x00020192, Access::read_only);
  od.define<std::uint8_t>(0x1001, 0, 0, Access::read_only);
  od.define_string(0x1008, 0, options_.device_name, Access::read_only);
  od.define<std::uint16_t>(0x1017, 0, 0);
  od.define<std::uint8_t>(0x1400, 0, 2, Access::read_only);
  od.define<std::uint32_t>(0x1400, 1, canopen::rpdo1_cob_id(node));
  od.define<std::uint8_t>(0x1400, 2, 255);
  od.define<std::uint8_t>(0x1800, 0, 5, Access::read_only);
  od.define<std::uint32_t>(0x1800, 1, canopen::tpdo1_cob_id(node));
  od.define<std::uint8_t>(0x1800, 2, 255);
  od.define<std::uint16_t>(0x1800, 3, premapped ? 10 : 0);
  od.define<std::uint16_t>(0x1800, 5, premapped ? 20 : 0);
  // The CiA 402 defaults: controlword alone, statusword alone.
  od.define<std::uint8_t>(0x1600, 0, premapped ? 2 : 1);
  od.define<std::uint8_t>(0x1A00, 0, premapped ? 2 : 1);
  for (std::uint8_t sub = 1; sub <= 8; ++sub) {
    od.define<std::uint32_t>(0x1600, sub, 0);
    od.define<std::uint32_t>(0x1A00, sub, 0);
  }
  od.set<std::uint32_t>(0x1600, 1, 0x60400010);
  od.set<std::uint32_t>(0x1A00, 1, 0x60410010);
  if (premapped) {
    od.set<std::uint32_t>(0x1600, 2, 0x607A0020);
    od.set<std::uint32_t>(0x1A00, 2, 0x60640020);
  }
  od.define_string(0x2000, 0, "", Access::read_write);
  od.define<std::uint16_t>(0x603F, 0, 0, Access::read_only);
  od.define<std::uint16_t>(0x6040, 0, 0);
  od.define<std::uint16_t>(0x6041, 0, 0, Access::read_only);
  od.define<std::int8_t>(0x6060, 0, 0);
  od.define<std::int8_t>(0x6061, 0, 0, Access::read_only);
  od.define<std::int32_t>(0x6064, 0, static_cast<std::int32_t>(std::lround(position_)),
                          Access::read_only);
  od.define<std::uint32_t>(0x6067, 0, 10);
  od.define<std::uint16_t>(0x6068, 0, 0);
  od.define<std::int32_t>(0x607A, 0, 0);
  od.define<std::uint32_t>(0x6081, 0, 10000);
  od.define<std::uint32_t>(0x6083, 0, 100000);
  od.define<std::uint32_t>(0x6084, 0, 100000);
  od.define<std::uint32_t>(0x6085, 0, 200000);
}

void SimDrive::run() {
  const auto started = std::chrono::steady_clock::now();
  auto seconds_now = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  {
    std::lock_guard lock(mutex_);
    emit(canopen::heartbeat_frame(options_.node_id, NmtState::boot_up));
    state_.nmt_state = NmtState::pre_operational;
    state_.power_state = PowerState::switch_on_disabled;  // self-test passed
    update_statusword();
  }
  double last_s = 0.0;
  while (!stop_) {
    pollfd ready{fd_, POLLIN, 0};
    ::poll(&ready, 1, 1);
    const double now_s = seconds_now();
    std::lock_guard lock(mutex_);
    for (;;) {
      std::array<std::uint8_t, 128> buffer{};
      const ssize_t got = ::read(fd_, buffer.data(), buffer.size());
      if (got == 0) return;  // the master closed its end
      if (got < 0) break;
      if (static_cast<std::size_t>(got) != sizeof(can_frame)) continue;
      can_frame frame{};
      std::copy_n(buffer.begin(), sizeof frame, reinterpret_cast<std::uint8_t*>(&frame));
      if (frame.len <= 8) handle_frame(frame);
    }
    // Small steps, so that a late wake-up does not overshoot.
    for (double dt = now_s - last_s; dt > 0.0; dt -= 0.001) step(std::min(dt, 0.001));
    last_s = now_s;
    produce(now_s);
  }
}

void SimDrive::emit(const can_frame& frame) {
  if (silent_) return;
  [[maybe_unused]] const ssize_t sent = ::write(fd_, &frame, sizeof frame);
}

void SimDrive::emergency(std::uint16_t code, std::uint8_t error_register,
                         std::array<std::uint8_t, 5> manufacturer) {
  dictionary_.set<std::uint8_t>(0x1001, 0, error_register);
  emit(canopen::emergency_frame(options_.node_id, {code, error_register, manufacturer}));
}

void SimDrive::handle_frame(const can_frame& frame) {
  if (silent_) return;
  if (frame.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) return;
  const canid_t id = frame.can_id & CAN_SFF_MASK;
  const std::uint32_t rpdo_cob = dictionary_.get<std::uint32_t>(0x1400, 1);
  if (id == canopen::kNmtCobId) {
    handle_nmt(frame);
  } else if (id == canopen::sdo_request_cob_id(options_.node_id)) {
    if (state_.nmt_state == NmtState::stopped) return;
    if (auto answer = sdo_server_.handle(frame)) {
      emit(frame_of(canopen::sdo_response_cob_id(options_.node_id),
                    std::vector<std::uint8_t>(answer->begin(), answer->end())));
    }
  } else if (!(rpdo_cob & kInvalid) && id == (rpdo_cob & CAN_SFF_MASK) &&
             state_.nmt_state == NmtState::operational) {
    handle_rpdo(frame);
  }
}

void SimDrive::handle_nmt(const can_frame& frame) {
  if (frame.len != 2) return;
  if (frame.data[1] != 0 && frame.data[1] != options_.node_id) return;
  switch (frame.data[0]) {
    case 0x01:
      state_.nmt_state = NmtState::operational;
      last_tpdo_s_ = -1.0;  // send TPDO1 at once
      break;
    case 0x02:
      state_.nmt_state = NmtState::stopped;
      break;
    case 0x80:
      state_.nmt_state = NmtState::pre_operational;
      break;
    case 0x81:
    case 0x82:
      reset_dictionary();
      state_.power_state = PowerState::switch_on_disabled;
      velocity_ = 0.0;
      acknowledge_ = halted_ = false;
      last_controlword_ = 0;
      emit(canopen::heartbeat_frame(options_.node_id, NmtState::boot_up));
      state_.nmt_state = NmtState::pre_operational;
      break;
    default:
      break;
  }
}

std::size_t SimDrive::mapped_bytes(std::uint16_t mapping_index) const {
  std::size_t bytes = 0;
  const auto count = dictionary_.get<std::uint8_t>(mapping_index, 0);
  for (std::uint8_t sub = 1; sub <= count; ++sub) {
    bytes += (dictionary_.get<std::uint32_t>(mapping_index, sub) & 0xFF) / 8;
  }
  return bytes;
}

std::vector<std::uint8_t> SimDrive::pack(std::uint16_t mapping_index) const {
  std::vector<std::uint8_t> data;
  const auto count = dictionary_.get<std::uint8_t>(mapping_index, 0);
  for (std::uint8_t sub = 1; sub <= count; ++sub) {
    const auto entry = dictionary_.get<std::uint32_t>(mapping_index, sub);
    const ObjectEntry* object = dictionary_.find(static_cast<std::uint16_t>(entry >> 16),
                                                 static_cast<std::uint8_t>(entry >> 8));
    const std::size_t size = (entry & 0xFF) / 8;
    for (std::size_t i = 0; i < size; ++i) {
      data.push_back(object && i < object->bytes.size() ? object->bytes[i] : 0);
    }
  }
  return data;
}

void SimDrive::handle_rpdo(const can_frame& frame) {
  if (frame.len != mapped_bytes(0x1600)) {
    emergency(0x8210, 0x10, {});  // PDO not processed: length error
    return;
  }
  std::size_t offset = 0;
  const auto count = dictionary_.get<std::uint8_t>(0x1600, 0);
  for (std::uint8_t sub = 1; sub <= count; ++sub) {
    const auto entry = dictionary_.get<std::uint32_t>(0x1600, sub);
    const std::size_t size = (entry & 0xFF) / 8;
    if (ObjectEntry* object = dictionary_.find(static_cast<std::uint16_t>(entry >> 16),
                                               static_cast<std::uint8_t>(entry >> 8))) {
      object->bytes.assign(frame.data + offset, frame.data + offset + size);
    }
    offset += size;
  }
  const auto controlword = dictionary_.get<std::uint16_t>(0x6040, 0);
  if (state_.controlwords.empty() || state_.controlwords.back() != controlword) {
    if (state_.controlwords.size() < 512) state_.controlwords.push_back(controlword);
  }
  apply_controlword(controlword);
}

void SimDrive::apply_controlword(std::uint16_t controlword) {
  const std::uint16_t previous = last_controlword_;
  last_controlword_ = controlword;
  PowerState& power = state_.power_state;
  if (power == PowerState::fault) {
    const bool rising_reset = (controlword & 0x80) && !(previous & 0x80);
    if (rising_reset && !fault_cause_) {
      power = PowerState::switch_on_disabled;
      ++state_.fault_resets;
      dictionary_.set<std::uint16_t>(0x603F, 0, 0);
      emergency(0x0000, 0, {});
    }
    update_statusword();
    return;
  }
  if (power == PowerState::fault_reaction_active) return;

  enum class Command { none, disable_voltage, quick_stop, shutdown, switch_on, enable_operation };
  Command command = Command::none;
  if (controlword & 0x80) {
    command = Command::none;
  } else if (!(controlword & 0x02)) {
    command = Command::disable_voltage;
  } else if ((controlword & 0x06) == 0x02) {
    command = Command::quick_stop;
  } else if ((controlword & 0x07) == 0x06) {
    command = Command::shutdown;
  } else if ((controlword & 0x0F) == 0x07) {
    command = Command::switch_on;
  } else if ((controlword & 0x0F) == 0x0F) {
    command = Command::enable_operation;
  }
  auto enter_operation = [&] {
    power = PowerState::operation_enabled;
    state_.target_counts = static_cast<std::int32_t>(std::lround(position_));
    acknowledge_ = halted_ = false;
  };
  switch (power) {
    case PowerState::switch_on_disabled:
      if (command == Command::shutdown) power = PowerState::ready_to_switch_on;
      break;
    case PowerState::ready_to_switch_on:
      if (command == Command::switch_on || command == Command::enable_operation) {
        power = PowerState::switched_on;
      } else if (command == Command::disable_voltage || command == Command::quick_stop) {
        power = PowerState::switch_on_disabled;
      }
      break;
    case PowerState::switched_on:
      if (command == Command::enable_operation && !refuse_operation_) {
        enter_operation();
      } else if (command == Command::shutdown) {
        power = PowerState::ready_to_switch_on;
      } else if (command == Command::disable_voltage || command == Command::quick_stop) {
        power = PowerState::switch_on_disabled;
      }
      break;
    case PowerState::operation_enabled:
      if (command == Command::switch_on) {
        power = PowerState::switched_on;
      } else if (command == Command::shutdown) {
        power = PowerState::ready_to_switch_on;
      } else if (command == Command::disable_voltage) {
        power = PowerState::switch_on_disabled;
      } else if (command == Command::quick_stop) {
        power = PowerState::quick_stop_active;
      }
      break;
    case PowerState::quick_stop_active:
      if (command == Command::disable_voltage) {
        power = PowerState::switch_on_disabled;
        quick_stop_input_ = false;
      } else if (command == Command::enable_operation && !quick_stop_input_) {
        enter_operation();
      }
      break;
    default:
      break;
  }
  const bool profile_position = dictionary_.get<std::int8_t>(0x6061, 0) == 1;
  if (power == PowerState::operation_enabled && profile_position) {
    halted_ = controlword & 0x100;
    const bool new_setpoint = controlword & 0x10;
    if (new_setpoint && !(previous & 0x10) && !ignore_setpoints_) {
      std::int32_t target = dictionary_.get<std::int32_t>(0x607A, 0);
      if (controlword & 0x40) target += state_.target_counts;
      state_.target_counts = target;
      acknowledge_ = true;
      ++state_.setpoints_accepted;
      state_.last_setpoint_immediate = controlword & 0x20;
      state_.last_setpoint_velocity = dictionary_.get<std::uint32_t>(0x6081, 0);
    }
    if (!new_setpoint) acknowledge_ = false;
  } else {
    acknowledge_ = false;
  }
  update_statusword();
}

void SimDrive::step(double dt_s) {
  PowerState& power = state_.power_state;
  const bool profile_position = dictionary_.get<std::int8_t>(0x6061, 0) == 1;
  if (power == PowerState::operation_enabled && profile_position) {
    const double max_speed = dictionary_.get<std::uint32_t>(0x6081, 0);
    const double acceleration = dictionary_.get<std::uint32_t>(0x6083, 0);
    const double deceleration = dictionary_.get<std::uint32_t>(0x6084, 0);
    if (halted_) {
      decelerate(velocity_, deceleration, dt_s);
    } else {
      const double distance = state_.target_counts - position_;
      if (std::abs(distance) <= 0.5 && std::abs(velocity_) <= acceleration * dt_s) {
        position_ = state_.target_counts;
        velocity_ = 0.0;
      } else {
        const double stopping = std::sqrt(2.0 * deceleration * std::abs(distance));
        const double wanted = std::copysign(std::min(max_speed, stopping), distance);
        const bool slowing = wanted * velocity_ >= 0.0 && std::abs(wanted) < std::abs(velocity_);
        const double limit = (slowing ? deceleration : acceleration) * dt_s;
        velocity_ += std::clamp(wanted - velocity_, -limit, limit);
      }
    }
  } else if (power == PowerState::quick_stop_active || power == PowerState::fault_reaction_active) {
    decelerate(velocity_, dictionary_.get<std::uint32_t>(0x6085, 0), dt_s);
    if (power == PowerState::fault_reaction_active && velocity_ == 0.0) power = PowerState::fault;
  } else {
    velocity_ = 0.0;
  }
  position_ += velocity_ * dt_s;
  state_.position_counts = static_cast<std::int32_t>(std::lround(position_));
  dictionary_.set<std::int32_t>(0x6064, 0, state_.position_counts);
  update_statusword();
}

void SimDrive::update_statusword() {
  const PowerState power = state_.power_state;
  std::uint16_t statusword = base_statusword(power) | 0x0200;  // remote
  const bool powered = power == PowerState::ready_to_switch_on ||
                       power == PowerState::switched_on || power == PowerState::operation_enabled ||
                       power == PowerState::quick_stop_active;
  if (powered && !refuse_operation_) statusword |= 0x0010;
  if (power == PowerState::operation_enabled && velocity_ == 0.0) {
    const double window = dictionary_.get<std::uint32_t>(0x6067, 0);
    if (halted_ || std::abs(state_.target_counts - position_) <= window) statusword |= 0x0400;
  }
  if (acknowledge_) statusword |= 0x1000;
  state_.statusword = statusword;
  state_.velocity_counts_per_s = velocity_;
  dictionary_.set<std::uint16_t>(0x6041, 0, statusword);
}

void SimDrive::produce(double now_s) {
  if (silent_) return;
  const auto heartbeat_ms = dictionary_.get<std::uint16_t>(0x1017, 0);
  if (heartbeat_ms > 0 && !heartbeat_stopped_ && now_s - last_heartbeat_s_ >= heartbeat_ms / 1e3) {
    emit(canopen::heartbeat_frame(options_.node_id, state_.nmt_state));
    last_heartbeat_s_ = now_s;
  }
  if (state_.nmt_state != NmtState::operational) return;
  const auto cob = dictionary_.get<std::uint32_t>(0x1800, 1);
  if ((cob & kInvalid) || dictionary_.get<std::uint8_t>(0x1800, 2) < 254) return;
  const std::vector<std::uint8_t> data = pack(0x1A00);
  const double inhibit_s = dictionary_.get<std::uint16_t>(0x1800, 3) * 1e-4;
  const double event_s = dictionary_.get<std::uint16_t>(0x1800, 5) * 1e-3;
  const double since_s = now_s - last_tpdo_s_;
  const bool due = last_tpdo_s_ < 0.0 || (data != last_tpdo_data_ && since_s >= inhibit_s) ||
                   (event_s > 0.0 && since_s >= event_s);
  if (!due) return;
  emit(frame_of(cob & CAN_SFF_MASK, data));
  last_tpdo_s_ = now_s;
  last_tpdo_data_ = data;
}

std::uint32_t SimDrive::read_object(std::uint16_t index, std::uint8_t subindex,
                                    std::vector<std::uint8_t>& value) {
  if (abort_code_ && index == abort_index_) return abort_code_;
  const ObjectEntry* entry = dictionary_.find(index, subindex);
  if (!entry) return dictionary_.has_index(index) ? 0x06090011 : 0x06020000;
  value = entry->bytes;
  return 0;
}

std::uint32_t SimDrive::check_write(std::uint16_t index, std::uint8_t subindex,
                                    const std::vector<std::uint8_t>& value) {
  const ObjectEntry* entry = dictionary_.find(index, subindex);
  if (!entry) return dictionary_.has_index(index) ? 0x06090011 : 0x06020000;
  if (entry->access == Access::read_only) return 0x06010002;
  if (!entry->variable_length && value.size() != entry->bytes.size()) {
    return value.size() > entry->bytes.size() ? 0x06070012 : 0x06070013;
  }
  if (index == 0x1600 || index == 0x1A00) {
    const std::uint16_t communication = index == 0x1600 ? 0x1400 : 0x1800;
    const bool valid = !(dictionary_.get<std::uint32_t>(communication, 1) & kInvalid);
    if (subindex == 0) {
      const std::uint8_t count = value[0];
      if (count > 8) return 0x06090031;
      if (count > 0 && valid) return 0x06040043;  // map only while the PDO is invalid
      std::size_t bits = 0;
      for (std::uint8_t sub = 1; sub <= count; ++sub) {
        bits += dictionary_.get<std::uint32_t>(index, sub) & 0xFF;
      }
      if (bits > 64) return 0x06040042;
    } else {
      if (dictionary_.get<std::uint8_t>(index, 0) != 0) return 0x06040043;
      const std::uint32_t mapped = static_cast<std::uint32_t>(value[0]) | value[1] << 8 |
                                   value[2] << 16 | static_cast<std::uint32_t>(value[3]) << 24;
      const ObjectEntry* object = dictionary_.find(static_cast<std::uint16_t>(mapped >> 16),
                                                   static_cast<std::uint8_t>(mapped >> 8));
      if (!object || object->bytes.size() * 8 != (mapped & 0xFF)) return 0x06040041;
    }
  }
  if ((index == 0x1400 || index == 0x1800) && subindex == 1) {
    const std::uint32_t old_cob = dictionary_.get<std::uint32_t>(index, 1);
    const std::uint32_t new_cob = static_cast<std::uint32_t>(value[0]) | value[1] << 8 |
                                  value[2] << 16 | static_cast<std::uint32_t>(value[3]) << 24;
    const bool both_valid = !(old_cob & kInvalid) && !(new_cob & kInvalid);
    if (both_valid && (old_cob & CAN_SFF_MASK) != (new_cob & CAN_SFF_MASK)) return 0x06090030;
  }
  if (index == 0x6060) {
    const auto mode = static_cast<std::int8_t>(value[0]);
    if (mode != 1 && mode != 3 && mode != 6) return 0x06090030;
  }
  return 0;
}

std::uint32_t SimDrive::write_object(std::uint16_t index, std::uint8_t subindex,
                                     const std::vector<std::uint8_t>& value) {
  if (abort_code_ && index == abort_index_) return abort_code_;
  if (const std::uint32_t code = check_write(index, subindex, value)) return code;
  dictionary_.find(index, subindex)->bytes = value;
  switch (index) {
    case 0x6060:
      dictionary_.set<std::int8_t>(0x6061, 0, static_cast<std::int8_t>(value[0]));
      state_.mode_display = static_cast<std::int8_t>(value[0]);
      break;
    case 0x6081:
      ++state_.profile_velocity_writes;
      break;
    case 0x6040:
      apply_controlword(dictionary_.get<std::uint16_t>(0x6040, 0));
      break;
    default:
      break;
  }
  return 0;
}

SimDriveState SimDrive::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

std::vector<std::uint32_t> SimDrive::client_aborts() const {
  std::lock_guard lock(mutex_);
  return sdo_server_.client_aborts();
}

void SimDrive::inject_fault(std::uint16_t error_code, std::uint8_t error_register,
                            std::array<std::uint8_t, 5> manufacturer, bool send_emcy) {
  std::lock_guard lock(mutex_);
  fault_cause_ = true;
  dictionary_.set<std::uint16_t>(0x603F, 0, error_code);
  PowerState& power = state_.power_state;
  const bool moving_states =
      power == PowerState::operation_enabled || power == PowerState::quick_stop_active;
  power = moving_states ? PowerState::fault_reaction_active : PowerState::fault;
  acknowledge_ = false;
  if (send_emcy) emergency(error_code, error_register, manufacturer);
  update_statusword();
}

void SimDrive::clear_fault_cause() {
  std::lock_guard lock(mutex_);
  fault_cause_ = false;
}

void SimDrive::abort_sdo_on(std::uint16_t index, std::uint32_t abort_code) {
  std::lock_guard lock(mutex_);
  abort_index_ = index;
  abort_code_ = abort_code;
}

void SimDrive::set_silent(bool silent) {
  std::lock_guard lock(mutex_);
  silent_ = silent;
}

void SimDrive::stop_heartbeat(bool stopped) {
  std::lock_guard lock(mutex_);
  heartbeat_stopped_ = stopped;
}

void SimDrive::refuse_operation(bool refuse) {
  std::lock_guard lock(mutex_);
  refuse_operation_ = refuse;
  update_statusword();
}

void SimDrive::ignore_setpoints(bool ignore) {
  std::lock_guard lock(mutex_);
  ignore_setpoints_ = ignore;
}

void SimDrive::quick_stop() {
  std::lock_guard lock(mutex_);
  if (state_.power_state == PowerState::operation_enabled) {
    state_.power_state = PowerState::quick_stop_active;
    quick_stop_input_ = true;  // held until the master disables the voltage
  }
  update_statusword();
}

void SimDrive::reboot() {
  std::lock_guard lock(mutex_);
  can_frame reset{};
  reset.can_id = canopen::kNmtCobId;
  reset.len = 2;
  reset.data[0] = 0x81;
  reset.data[1] = options_.node_id;
  handle_nmt(reset);
  update_statusword();
}

void SimDrive::send_frame(const can_frame& frame) {
  std::lock_guard lock(mutex_);
  [[maybe_unused]] const ssize_t sent = ::write(fd_, &frame, sizeof frame);
}

void SimDrive::send_raw(const void* bytes, std::size_t size) {
  std::lock_guard lock(mutex_);
  [[maybe_unused]] const ssize_t sent = ::write(fd_, bytes, size);
}

void SimDrive::send_error_frame(canid_t error_class, std::uint8_t controller_status) {
  can_frame frame{};
  frame.can_id = CAN_ERR_FLAG | error_class;
  frame.len = 8;
  frame.data[1] = controller_status;
  send_frame(frame);
}

}  // namespace firetrack::drivers::cia402_sim
