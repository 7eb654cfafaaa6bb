#include "drive_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace firetrack::drivers::testing {
namespace {

int registers_needed(const ModbusAxisConfig& config) {
  int highest = std::max({config.control_word_register, config.status_word.address,
                          config.target_position_register + 1, config.actual_position.address + 1,
                          config.speed_register + config.speed_words - 1});
  if (config.fault_code) highest = std::max(highest, config.fault_code->address);
  return highest + 4;
}

// Plain arithmetic, not the driver's codec.
double words_to_signed(std::uint16_t first, std::uint16_t second, WordOrder order) {
  const std::int64_t high = order == WordOrder::high_first ? first : second;
  const std::int64_t low = order == WordOrder::high_first ? second : first;
  std::int64_t value = high * 65536 + low;
  if (value >= 2147483648LL) value -= 4294967296LL;
  return static_cast<double>(value);
}

void signed_to_words(double value, WordOrder order, std::uint16_t* words) {
  std::int64_t bits = std::llround(value);
  if (bits < 0) bits += 4294967296LL;
  const auto high = static_cast<std::uint16_t>(bits / 65536);
  const auto low = static_cast<std::uint16_t>(bits % 65536);
  words[0] = order == WordOrder::high_first ? high : low;
  words[1] = order == WordOrder::high_first ? low : high;
}

}  // namespace

DriveSimulator::DriveSimulator(const ModbusAxisConfig& config)
    : config_(config), last_advance_(std::chrono::steady_clock::now()) {
  const int count = registers_needed(config);
  mapping_ = modbus_mapping_new_start_address(0, 0, 0, 0, 0, static_cast<unsigned>(count), 0,
                                              static_cast<unsigned>(count));
  if (mapping_ == nullptr) throw std::runtime_error("modbus_mapping_new_start_address failed");
  publish_locked();
}

DriveSimulator::~DriveSimulator() { modbus_mapping_free(mapping_); }

std::uint16_t* DriveSimulator::cell_locked(RegisterType type, int address) const {
  return type == RegisterType::input ? &mapping_->tab_input_registers[address]
                                     : &mapping_->tab_registers[address];
}

void DriveSimulator::advance() {
  std::lock_guard lock(mutex_);
  advance_locked();
  publish_locked();
}

void DriveSimulator::advance_locked() {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed_s = std::chrono::duration<double>(now - last_advance_).count();
  last_advance_ = now;
  if (!moving_) return;
  const double remaining = target_counts_ - position_counts_;
  const double step = speed_counts_per_s_ * elapsed_s;
  if (std::abs(remaining) <= step) {
    position_counts_ = target_counts_;
    moving_ = false;
  } else {
    position_counts_ += std::copysign(step, remaining);
  }
}

void DriveSimulator::after_write_locked(int address, int count) {
  const int control = config_.control_word_register;
  if (control >= address && control < address + count) {
    on_control_word_locked(mapping_->tab_registers[control]);
  }
}

void DriveSimulator::on_control_word_locked(std::uint16_t word) {
  const std::uint16_t rising = static_cast<std::uint16_t>(word & ~control_word_);
  control_word_ = word;
  control_words_.push_back(word);
  if ((rising & kResetBit) != 0 && fault_ && !fault_cause_) {
    fault_ = false;
    fault_code_ = 0;
  }
  enabled_ = (word & kEnableBit) != 0 && !fault_;
  if (!enabled_ || (word & kHaltBit) != 0) {
    moving_ = false;
    target_counts_ = position_counts_;
    return;
  }
  if ((rising & kStartBit) != 0) {
    const std::uint16_t* target = &mapping_->tab_registers[config_.target_position_register];
    const std::uint16_t* speed = &mapping_->tab_registers[config_.speed_register];
    target_counts_ = words_to_signed(target[0], target[1], config_.word_order);
    double units = speed[0];
    if (config_.speed_words == 2) {
      units = config_.word_order == WordOrder::high_first ? speed[0] * 65536.0 + speed[1]
                                                          : speed[1] * 65536.0 + speed[0];
    }
    speed_counts_per_s_ = units / config_.speed_units_per_dps * config_.counts_per_deg;
    moving_ = target_counts_ != position_counts_;
  }
}

void DriveSimulator::publish_locked() {
  std::uint16_t status = 0;
  auto set = [&status](int bit, bool on) {
    if (on) status = static_cast<std::uint16_t>(status | (1U << bit));
  };
  set(config_.enabled_bit, enabled_);
  set(config_.in_position_bit, !moving_ && !fault_);
  set(config_.fault_bit, fault_);
  if (config_.moving_bit) set(*config_.moving_bit, moving_);
  if (config_.limit_bit) set(*config_.limit_bit, limit_);
  *cell_locked(config_.status_word.type, config_.status_word.address) = status;
  std::uint16_t words[2];
  signed_to_words(position_counts_, config_.word_order, words);
  cell_locked(config_.actual_position.type, config_.actual_position.address)[0] = words[0];
  cell_locked(config_.actual_position.type, config_.actual_position.address)[1] = words[1];
  if (config_.fault_code) {
    *cell_locked(config_.fault_code->type, config_.fault_code->address) = fault_code_;
  }
}

void DriveSimulator::inject_fault(std::uint16_t code) {
  std::lock_guard lock(mutex_);
  advance_locked();
  fault_ = true;
  fault_cause_ = true;
  fault_code_ = code;
  enabled_ = false;
  moving_ = false;
  target_counts_ = position_counts_;
  publish_locked();
}

void DriveSimulator::clear_fault_cause() {
  std::lock_guard lock(mutex_);
  fault_cause_ = false;
}

void DriveSimulator::set_position_deg(double position_deg) {
  std::lock_guard lock(mutex_);
  position_counts_ = std::round(position_deg * config_.counts_per_deg);
  target_counts_ = position_counts_;
  moving_ = false;
  publish_locked();
}

void DriveSimulator::set_limit(bool active) {
  std::lock_guard lock(mutex_);
  limit_ = active;
  publish_locked();
}

double DriveSimulator::position_deg() const {
  std::lock_guard lock(mutex_);
  return position_counts_ / config_.counts_per_deg;
}

double DriveSimulator::target_deg() const {
  std::lock_guard lock(mutex_);
  return target_counts_ / config_.counts_per_deg;
}

double DriveSimulator::speed_dps() const {
  std::lock_guard lock(mutex_);
  return speed_counts_per_s_ / config_.counts_per_deg;
}

bool DriveSimulator::enabled() const {
  std::lock_guard lock(mutex_);
  return enabled_;
}

bool DriveSimulator::moving() const {
  std::lock_guard lock(mutex_);
  return moving_;
}

bool DriveSimulator::faulted() const {
  std::lock_guard lock(mutex_);
  return fault_;
}

std::vector<std::uint16_t> DriveSimulator::control_words() const {
  std::lock_guard lock(mutex_);
  return control_words_;
}

std::uint16_t DriveSimulator::raw_register(RegisterType type, int address) const {
  std::lock_guard lock(mutex_);
  return *cell_locked(type, address);
}

}  // namespace firetrack::drivers::testing
