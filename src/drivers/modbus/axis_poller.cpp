#include "axis_poller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "register_codec.hpp"

namespace firetrack::drivers::modbus_detail {

AxisPoller::AxisPoller(const ModbusAxisConfig& config, const ModbusBusConfig& bus,
                       std::string where, const hal::Clock& clock, hal::Timestamp started)
    : config_(config),
      where_(std::move(where)),
      clock_(clock),
      health_(bus.lost_after_failed_polls, hal::from_seconds(bus.lost_after_s), started) {}

RequestResult AxisPoller::poll(ModbusLink& link, const AxisRequests& requests) {
  Sample sample;
  if (RequestResult result = read_sample(link, sample); !result.ok()) return result;
  take_sample(sample);
  if (drive_faulted_ && config_.fault_code) {
    if (RequestResult result = read_fault_code(link); !result.ok()) return result;
  } else if (!drive_faulted_) {
    fault_code_.reset();
  }
  return write_commands(link, requests);
}

RequestResult AxisPoller::read_sample(ModbusLink& link, Sample& sample) {
  const RegisterRef& status = config_.status_word;
  const RegisterRef& position = config_.actual_position;
  const hal::Timestamp before = clock_.now();
  RequestResult result;
  std::uint16_t position_words[2] = {0, 0};
  // Adjacent registers of one type come in one request.
  if (status.type == position.type &&
      (position.address == status.address + 1 || status.address == position.address + 2)) {
    const int first = std::min(status.address, position.address);
    std::uint16_t words[3] = {0, 0, 0};
    result = link.read(config_.unit_id, status.type, first, 3, words, counters_);
    sample.status_word = words[status.address - first];
    position_words[0] = words[position.address - first];
    position_words[1] = words[position.address - first + 1];
  } else {
    result =
        link.read(config_.unit_id, status.type, status.address, 1, &sample.status_word, counters_);
    if (!result.ok()) return result;
    result =
        link.read(config_.unit_id, position.type, position.address, 2, position_words, counters_);
  }
  if (!result.ok()) return result;
  sample.position_counts = decode_int32(position_words[0], position_words[1], config_.word_order);
  const hal::Timestamp after = clock_.now();
  sample.taken = before + (after - before) / 2;
  return result;
}

RequestResult AxisPoller::read_fault_code(ModbusLink& link) {
  std::uint16_t code = 0;
  RequestResult result = link.read(config_.unit_id, config_.fault_code->type,
                                   config_.fault_code->address, 1, &code, counters_);
  if (result.ok()) fault_code_ = code;
  return result;
}

void AxisPoller::take_sample(const Sample& sample) {
  const std::uint16_t word = sample.status_word;
  enabled_ = bit_set(word, config_.enabled_bit);
  in_position_ = bit_set(word, config_.in_position_bit);
  drive_faulted_ = bit_set(word, config_.fault_bit);
  moving_ = config_.moving_bit && bit_set(word, *config_.moving_bit);
  limit_ = config_.limit_bit && bit_set(word, *config_.limit_bit);
  const double position_deg = counts_to_degrees(sample.position_counts, config_.counts_per_deg);
  if (have_sample_ && sample.taken > sampled_) {
    velocity_dps_ = (position_deg - position_deg_) / hal::seconds(sample.taken - sampled_);
  } else {
    velocity_dps_ = 0.0;
  }
  position_deg_ = position_deg;
  sampled_ = sample.taken;
  have_sample_ = true;
}

RequestResult AxisPoller::write_commands(ModbusLink& link, const AxisRequests& requests) {
  if (requests.fault_reset_generation != written_fault_reset_generation_) {
    // Only a faulted drive is sent the reset: on a healthy one the sequence
    // could disable it.
    if (drive_faulted_) {
      if (RequestResult result = write_sequence(link, config_.fault_reset_sequence); !result.ok()) {
        return result;
      }
      written_motion_.reset();
    }
    written_fault_reset_generation_ = requests.fault_reset_generation;
  }
  if (requests.power_generation != written_power_generation_) {
    const auto& sequence = requests.enabled ? config_.enable_sequence : config_.disable_sequence;
    if (RequestResult result = write_sequence(link, sequence); !result.ok()) return result;
    written_power_generation_ = requests.power_generation;
    // The motion follows once the drive reports the new state.
    written_motion_.reset();
    return {};
  }
  if (!requests.enabled || !enabled_ || drive_faulted_) {
    // A drive that cannot move drops its command; it goes out again later.
    written_motion_.reset();
    return {};
  }
  if (written_motion_ == requests.motion) return {};
  written_motion_.reset();
  if (RequestResult result = write_motion(link, requests.motion); !result.ok()) return result;
  written_motion_ = requests.motion;
  return {};
}

RequestResult AxisPoller::write_sequence(ModbusLink& link,
                                         const std::vector<std::uint16_t>& sequence) {
  for (std::size_t index = 0; index < sequence.size(); ++index) {
    if (index > 0 && config_.sequence_step_delay_s > 0.0) {
      // Real time between two writes, for the drive to act on the first: a
      // pause the drive needs, not a deadline, so not on the injected clock.
      std::this_thread::sleep_for(hal::from_seconds(config_.sequence_step_delay_s));
    }
    RequestResult result =
        link.write(config_.unit_id, config_.control_word_register, {sequence[index]},
                   config_.use_write_single_register, counters_);
    if (!result.ok()) return result;
  }
  return {};
}

RequestResult AxisPoller::write_motion(ModbusLink& link, const MotionRequest& motion) {
  if (motion.kind == MotionRequest::Kind::halt) {
    return write_sequence(link, config_.halt_sequence);
  }
  const std::array<std::uint16_t, 2> target =
      encode_int32(motion.target_counts, config_.word_order);
  const std::vector<std::uint16_t> speed =
      encode_unsigned(motion.speed_units, config_.speed_words, config_.word_order);
  RequestResult result;
  if (config_.speed_register == config_.target_position_register + 2) {
    std::vector<std::uint16_t> words = {target[0], target[1]};
    words.insert(words.end(), speed.begin(), speed.end());
    result = link.write(config_.unit_id, config_.target_position_register, words, false, counters_);
  } else {
    result = link.write(config_.unit_id, config_.target_position_register, {target[0], target[1]},
                        false, counters_);
    if (!result.ok()) return result;
    result = link.write(config_.unit_id, config_.speed_register, speed,
                        config_.use_write_single_register, counters_);
  }
  if (!result.ok()) return result;
  return write_sequence(link, config_.start_move_sequence);
}

void AxisPoller::forget_written() { written_motion_.reset(); }

AxisHealth::Change AxisPoller::record(const RequestResult& result, hal::Timestamp now) {
  if (result.ok()) return health_.record_good(now);
  ++counters_.failed_polls;
  counters_.last_error = result.message;
  const AxisHealth::Change change = health_.record_failure(now, result.message);
  // A velocity across a gap in the samples would mean nothing.
  if (health_.lost()) have_sample_ = false;
  return change;
}

AxisHealth::Change AxisPoller::record_unpolled(hal::Timestamp now) { return health_.check(now); }

hal::AxisStatus AxisPoller::status(const AxisRequests& requests) const {
  hal::AxisStatus status;
  status.enabled = enabled_;
  status.position_deg = position_deg_;
  status.velocity_dps = velocity_dps_;
  status.updated = sampled_;
  const MotionRequest& motion = requests.motion;
  status.target_deg = motion.kind == MotionRequest::Kind::move ? motion.target_deg : position_deg_;
  const bool stationary = config_.moving_bit ? !moving_ : in_position_;
  if (motion.kind == MotionRequest::Kind::halt) {
    status.settled = have_sample_ && stationary;
  } else {
    status.settled =
        written_motion_ == motion && in_position_ && stationary &&
        std::abs(position_deg_ - motion.target_deg) <= config_.in_position_tolerance_deg;
  }
  char detail[96];
  if (health_.lost()) {
    status.fault = hal::AxisFault::communication_lost;
    status.fault_detail = where_ + ": " + health_.reason();
    status.settled = false;
  } else if (drive_faulted_) {
    status.fault = hal::AxisFault::drive_fault;
    if (fault_code_) {
      std::snprintf(detail, sizeof detail, ": drive fault, code 0x%04X (%u)",
                    static_cast<unsigned>(*fault_code_), static_cast<unsigned>(*fault_code_));
    } else {
      std::snprintf(detail, sizeof detail, ": drive fault (fault status bit %d)",
                    config_.fault_bit);
    }
    status.fault_detail = where_ + detail;
  } else if (limit_) {
    status.fault = hal::AxisFault::limit_reached;
    std::snprintf(detail, sizeof detail, ": limit reached (status bit %d)", *config_.limit_bit);
    status.fault_detail = where_ + detail;
  }
  return status;
}

}  // namespace firetrack::drivers::modbus_detail
