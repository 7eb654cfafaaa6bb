#include "axis_bus.hpp"

#include <linux/can/error.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "text_and_time.hpp"

namespace firetrack::drivers {

namespace {

using cia402::PowerState;
namespace cw = cia402::controlword;
namespace sw = cia402::statusword;

std::string_view command_name(std::uint16_t controlword) {
  switch (controlword) {
    case cw::kDisableVoltage:
      return "disable voltage";
    case cw::kShutdown:
      return "shutdown";
    case cw::kSwitchOn:
      return "switch on";
    case cw::kEnableOperation:
      return "enable operation";
    default:
      return "controlword";
  }
}

}  // namespace

AxisBus::AxisBus(const Cia402AxisConfig& config, CanTransport& transport, AxisShared& shared,
                 const hal::Clock& clock)
    : config_(config),
      transport_(transport),
      shared_(shared),
      clock_(clock),
      node_(static_cast<std::uint8_t>(config.node_id)),
      period_(std::chrono::milliseconds(config.cycle_period_ms)),
      transition_timeout_(std::chrono::milliseconds(config.state_transition_timeout_ms)),
      heartbeat_timeout_(
          hal::from_seconds(config.heartbeat_period_ms * config.heartbeat_timeout_factor / 1000.0)),
      sdo_(transport, node_, std::chrono::milliseconds(config.sdo_timeout_ms), clock,
           [this](const can_frame& frame) { handle_frame(frame); }),
      motion_(transition_timeout_),
      velocity_(
          std::max<hal::Duration>(std::chrono::milliseconds(50),
                                  2 * std::chrono::milliseconds(config.tpdo_event_timer_ms))) {}

std::string AxisBus::node_text() const {
  return "cia402 node " + std::to_string(config_.node_id) + " on " + config_.interface;
}

bool AxisBus::stop_requested() const {
  std::lock_guard lock(shared_.mutex);
  return shared_.stop;
}

void AxisBus::run() {
  hal::Timestamp next_cycle = clock_.now();
  while (!stop_requested()) {
    if (clock_.now() >= next_cycle) {
      cycle(clock_.now());
      next_cycle = clock_.now() + period_;
    }
    can_frame frame{};
    // The wait itself is the OS's (a poll on the CAN descriptor and the wake
    // eventfd), so that frames and commands end it at once; only its length
    // comes from the injected clock, which every deadline here is on.
    switch (transport_.receive(frame, next_cycle - clock_.now())) {
      case ReceiveResult::frame:
        handle_frame(frame);
        break;
      case ReceiveResult::woken:
        // A command: act on it now rather than at the next period.
        next_cycle = clock_.now();
        break;
      case ReceiveResult::malformed:
        note_malformed(transport_.error(), clock_.now());
        break;
      case ReceiveResult::failed: {
        raise_communication_fault("CAN: " + transport_.error());
        publish(PowerState::unknown);
        // A failed descriptor fails at once: do not spin on it.
        std::unique_lock lock(shared_.mutex);
        shared_.stop_signal.wait_for(lock, std::chrono::milliseconds(100),
                                     [this] { return shared_.stop; });
        break;
      }
      case ReceiveResult::timeout:
        break;
    }
  }
  shut_down();
}

void AxisBus::cycle(hal::Timestamp now) {
  AxisCommands commands;
  {
    std::lock_guard lock(shared_.mutex);
    commands = shared_.commands;
  }
  take_requests(commands);
  if (setup_wanted_) {
    set_up(now);
    now = clock_.now();
  }
  if (!set_up_) {
    take_motion(commands, PowerState::unknown, false);
    publish(PowerState::unknown);
    return;
  }
  check_deadlines(now);
  const PowerState state = cia402::decode_power_state(statusword_);
  if (was_operating_ && !communication_fault_ && state != PowerState::operation_enabled &&
      state != PowerState::fault && state != PowerState::fault_reaction_active) {
    // Not asked for (a quick stop input, the drive's own reaction): do not
    // power up again behind the control code's back.
    raise_drive_fault(node_text() + ": the drive left 'operation enabled' on its own, now '" +
                      std::string(cia402::power_state_name(state)) + "' (statusword " +
                      hex_text(statusword_, 4) + ")");
  }
  const bool want_enabled =
      commands.enable_requested && !communication_fault_ && !latched_drive_fault_;
  std::uint16_t controlword = power_controlword(state, want_enabled, now);
  const bool operating =
      state == PowerState::operation_enabled && want_enabled && !pending_step_ && set_up_;
  // Entering operation: hold where the drive stands, so that nothing jumps.
  if (operating && !was_operating_) motion_.hold(position_counts_);
  was_operating_ = operating;
  take_motion(commands, state, operating);

  std::int32_t target_counts = position_counts_;
  if (operating) {
    if (auto error = motion_.update(statusword_, now)) {
      raise_drive_fault(node_text() + ": " + *error);
    } else if (motion_.requesting() && !ensure_profile_velocity()) {
      motion_.hold(position_counts_);
    }
    target_counts = motion_.target_counts();
    controlword = cw::kEnableOperation | motion_.controlword_bits();
    if (communication_fault_ || latched_drive_fault_) {
      controlword = cw::kEnableOperation | cw::kHalt;
      was_operating_ = false;
    }
  }
  if (state == PowerState::fault && !fault_code_read_) read_fault_code();
  send_rpdo(controlword, target_counts, now);
  publish(state);
}

void AxisBus::take_requests(const AxisCommands& commands) {
  if (commands.reset_requests == seen_reset_requests_) return;
  seen_reset_requests_ = commands.reset_requests;
  latched_drive_fault_.reset();
  if (communication_fault_ || !set_up_) {
    // The node may have restarted or lost its settings: set it up afresh.
    communication_fault_.reset();
    setup_wanted_ = true;
  }
  reset_pending_ = true;
}

void AxisBus::set_up(hal::Timestamp now) {
  setup_wanted_ = false;
  set_up_ = false;
  was_operating_ = false;
  pending_step_.reset();
  reset_phase_ = ResetPhase::none;
  spdlog::info("{}: setting the drive up", node_text());
  auto result =
      set_up_drive(sdo_, transport_, config_, clock_, [this] { return stop_requested(); });
  if (!result) {
    setup_error_ = result.error().message;
    setup_fault_ = result.error().fault;
    spdlog::error("{}: {}", node_text(), setup_error_);
    return;
  }
  identity_ = result.value();
  setup_error_.clear();
  setup_fault_.reset();
  communication_fault_.reset();
  statusword_ = identity_.statusword;
  position_counts_ = identity_.position_counts;
  const hal::Timestamp done = std::max(now, clock_.now());
  position_at_ = started_at_ = last_heartbeat_at_ = last_tpdo_at_ = done;
  velocity_.clear();
  velocity_.add(done, position_counts_ / config_.counts_per_deg);
  written_profile_velocity_ = identity_.profile_velocity;
  motion_.hold(position_counts_);
  set_up_ = true;
  spdlog::info("{}: set up ('{}', device type {}), {}", node_text(), identity_.device_name,
               hex_text(identity_.device_type, 8),
               cia402::power_state_name(cia402::decode_power_state(statusword_)));
}

void AxisBus::check_deadlines(hal::Timestamp now) {
  if (communication_fault_) return;
  const std::string limit = " (heartbeat_period_ms " + std::to_string(config_.heartbeat_period_ms) +
                            " x heartbeat_timeout_factor)";
  if (now - last_heartbeat_at_ > heartbeat_timeout_) {
    raise_communication_fault("no heartbeat from node " + std::to_string(config_.node_id) +
                              " for " + ms_text(now - last_heartbeat_at_) + limit);
  } else if (now - last_tpdo_at_ > heartbeat_timeout_) {
    raise_communication_fault("no TPDO1 from node " + std::to_string(config_.node_id) + " for " +
                              ms_text(now - last_tpdo_at_) + limit);
  }
}

std::uint16_t AxisBus::power_controlword(PowerState state, bool want_enabled, hal::Timestamp now) {
  if (state == PowerState::fault) {
    in_fault_ = true;
    pending_step_.reset();
    if (reset_pending_) {
      reset_pending_ = false;
      reset_phase_ = ResetPhase::low;
      reset_failed_ = false;
    }
    switch (reset_phase_) {
      case ResetPhase::low:
        // Bit 7 low for one cycle first: the drive acts on the rising edge.
        reset_phase_ = ResetPhase::high;
        reset_deadline_ = now + transition_timeout_;
        return cw::kDisableVoltage;
      case ResetPhase::high:
        if (now <= reset_deadline_) return cw::kFaultReset;
        reset_phase_ = ResetPhase::none;
        reset_failed_ = true;
        spdlog::warn("{}: the fault reset did not clear the fault within {}", node_text(),
                     ms_text(transition_timeout_));
        return cw::kDisableVoltage;
      case ResetPhase::none:
        return cw::kDisableVoltage;
    }
  }
  if (in_fault_) {
    in_fault_ = false;
    spdlog::info("{}: the drive left its fault state", node_text());
    reset_phase_ = ResetPhase::none;
    reset_failed_ = false;
    fault_code_read_ = false;
    fault_code_.reset();
    last_emergency_.reset();
  }
  if (state != PowerState::fault_reaction_active) reset_pending_ = false;
  if ((communication_fault_ || latched_drive_fault_) && state == PowerState::operation_enabled) {
    // Stop the joint but keep it powered and holding; a reset decides the rest.
    pending_step_.reset();
    return cw::kEnableOperation | cw::kHalt;
  }
  if (pending_step_) {
    if (state == pending_step_->expected || state != step_from_) {
      pending_step_.reset();
    } else if (now > step_deadline_) {
      std::string detail = node_text() + ": the drive did not reach '" +
                           std::string(cia402::power_state_name(pending_step_->expected)) +
                           "' within " + ms_text(transition_timeout_) + " of '" +
                           std::string(command_name(pending_step_->controlword)) +
                           "' (statusword " + hex_text(statusword_, 4) + ", still '" +
                           std::string(cia402::power_state_name(state)) + "')";
      if (pending_step_->expected == PowerState::operation_enabled ||
          pending_step_->expected == PowerState::switched_on) {
        if (!(statusword_ & sw::kVoltageEnabled)) detail += "; no main voltage (bit 4 clear)";
      }
      raise_drive_fault(detail);
      pending_step_.reset();
      want_enabled = false;
    } else {
      return pending_step_->controlword;
    }
  }
  if (auto step = cia402::next_power_step(state, want_enabled)) {
    pending_step_ = step;
    step_from_ = state;
    step_deadline_ = now + transition_timeout_;
    return step->controlword;
  }
  switch (state) {
    case PowerState::operation_enabled:
      return cw::kEnableOperation;
    case PowerState::ready_to_switch_on:
      return cw::kShutdown;
    default:
      return cw::kDisableVoltage;
  }
}

void AxisBus::take_motion(const AxisCommands& commands, PowerState state, bool operating) {
  if (commands.motion_sequence == seen_motion_sequence_) return;
  if (operating) {
    seen_motion_sequence_ = commands.motion_sequence;
    const AxisMotionCommand& command = commands.motion;
    cia402::MotionRequest request;
    request.kind = command.kind;
    const double speed_dps = std::min(std::abs(command.speed_dps), config_.max_speed_dps);
    request.speed_counts_per_s = to_counts(speed_dps, config_.counts_per_deg);
    request.target_counts = to_position_counts(command.position_deg);
    motion_.command(request, position_counts_);
    return;
  }
  // A command waits while the drive is being enabled; where it will not be
  // (disabled, faulted) it is dropped, as the simulator drops it.
  const bool will_operate = set_up_ && commands.enable_requested && !communication_fault_ &&
                            !latched_drive_fault_ && state != PowerState::fault &&
                            state != PowerState::fault_reaction_active;
  if (!will_operate) seen_motion_sequence_ = commands.motion_sequence;
}

std::int32_t AxisBus::to_position_counts(double position_deg) const {
  const double counts = std::round(position_deg * config_.counts_per_deg);
  constexpr double kMin = std::numeric_limits<std::int32_t>::min();
  constexpr double kMax = std::numeric_limits<std::int32_t>::max();
  return static_cast<std::int32_t>(std::clamp(counts, kMin, kMax));
}

bool AxisBus::ensure_profile_velocity() {
  const auto request = motion_.requesting();
  if (!request || request->velocity_counts_per_s == written_profile_velocity_) return true;
  const std::uint32_t velocity = request->velocity_counts_per_s;
  if (auto error = sdo_.write<std::uint32_t>(0x6081, 0, velocity)) {
    const std::string detail =
        node_text() + ": writing profile velocity 0x6081:00 = " + std::to_string(velocity) + ": " +
        error->message;
    if (error->kind == canopen::SdoError::Kind::aborted) {
      raise_drive_fault(detail);
    } else {
      raise_communication_fault(detail);
    }
    return false;
  }
  written_profile_velocity_ = velocity;
  return true;
}

void AxisBus::read_fault_code() {
  fault_code_read_ = true;
  // The EMCY may have been lost; the drive keeps the code in 0x603F.
  auto code = sdo_.read<std::uint16_t>(0x603F, 0);
  if (code) {
    fault_code_ = code.value();
  } else {
    spdlog::warn("{}: reading the error code 0x603F: {}", node_text(), code.error().message);
  }
}

void AxisBus::send_rpdo(std::uint16_t controlword, std::int32_t target_counts, hal::Timestamp now) {
  can_frame frame{};
  frame.can_id = canopen::rpdo1_cob_id(node_);
  frame.len = 6;
  const auto target = static_cast<std::uint32_t>(target_counts);
  frame.data[0] = static_cast<std::uint8_t>(controlword & 0xFF);
  frame.data[1] = static_cast<std::uint8_t>(controlword >> 8);
  for (int i = 0; i < 4; ++i) frame.data[2 + i] = static_cast<std::uint8_t>(target >> (8 * i));
  if (transport_.send(frame)) return;
  std::uint64_t suppressed = 0;
  if (send_log_.allow(now, suppressed)) {
    spdlog::warn("{}: RPDO1 not sent: {}{}", node_text(), transport_.error(),
                 suppressed_text(suppressed));
  }
}

void AxisBus::raise_communication_fault(const std::string& detail) {
  if (communication_fault_) return;
  communication_fault_ = detail;
  spdlog::error("{}: communication lost: {}", node_text(), detail);
}

void AxisBus::raise_drive_fault(const std::string& detail) {
  if (latched_drive_fault_) return;
  latched_drive_fault_ = detail;
  spdlog::error("{}", detail);
}

std::string AxisBus::drive_fault_detail() const {
  std::string detail =
      node_text() + ": the drive reports a fault (statusword " + hex_text(statusword_, 4) + ")";
  if (last_emergency_) {
    detail += ": " + canopen::describe(*last_emergency_);
  } else if (fault_code_) {
    detail += ": error code " + hex_text(*fault_code_, 4) + " (" +
              std::string(canopen::emergency_code_text(*fault_code_)) + ") from 0x603F";
  } else {
    detail += ": no EMCY received";
  }
  if (statusword_ & sw::kFollowingError) detail += ", following error";
  if (reset_failed_) detail += "; the fault reset did not clear it (is the cause still present?)";
  return detail;
}

void AxisBus::publish(PowerState state) {
  hal::AxisStatus status;
  // Without communication the drive's state is not known: not enabled.
  status.enabled = set_up_ && !communication_fault_ && state == PowerState::operation_enabled;
  status.position_deg = position_counts_ / config_.counts_per_deg;
  status.velocity_dps = velocity_.velocity_dps();
  const auto target = was_operating_ ? motion_.move_target() : std::nullopt;
  status.target_deg = target ? *target / config_.counts_per_deg : status.position_deg;
  status.updated = position_at_;
  if (!set_up_ && setup_fault_) {
    status.fault = *setup_fault_;
    status.fault_detail = node_text() + ": " + setup_error_;
  } else if (communication_fault_) {
    status.fault = hal::AxisFault::communication_lost;
    status.fault_detail = node_text() + ": " + *communication_fault_;
  } else if (set_up_ &&
             (state == PowerState::fault || state == PowerState::fault_reaction_active)) {
    status.fault = hal::AxisFault::drive_fault;
    status.fault_detail = drive_fault_detail();
  } else if (latched_drive_fault_) {
    status.fault = hal::AxisFault::drive_fault;
    status.fault_detail = *latched_drive_fault_;
  }
  const bool standstill = std::abs(status.velocity_dps) <= config_.standstill_speed_dps;
  const bool motion_settled =
      was_operating_ && status.fault == hal::AxisFault::none &&
      motion_.settled(statusword_, position_counts_,
                      to_counts(config_.position_tolerance_deg, config_.counts_per_deg),
                      standstill);

  std::lock_guard lock(shared_.mutex);
  // A command the bus has not taken yet is not settled, whatever the drive says.
  status.settled = motion_settled && shared_.commands.motion_sequence == seen_motion_sequence_;
  if (shared_.commands.motion_sequence != seen_motion_sequence_ &&
      shared_.commands.motion.kind == cia402::MotionRequest::Kind::move) {
    status.target_deg = shared_.commands.motion.position_deg;
  }
  shared_.status = status;
  Cia402Diagnostics& diagnostics = shared_.diagnostics;
  diagnostics.set_up = set_up_;
  diagnostics.setup_error = setup_error_;
  diagnostics.device_name = identity_.device_name;
  diagnostics.device_type = identity_.device_type;
  diagnostics.power_state = std::string(cia402::power_state_name(state));
  diagnostics.statusword = statusword_;
  diagnostics.last_emergency = last_emergency_ ? canopen::describe(*last_emergency_) : "";
  diagnostics.malformed_frames = malformed_frames_ + sdo_.malformed_frames();
}

void AxisBus::shut_down() {
  if (!set_up_) return;
  const hal::Timestamp now = clock_.now();
  if (!communication_fault_ &&
      cia402::decode_power_state(statusword_) == PowerState::operation_enabled) {
    // Stop before the power stage goes off, within the transition timeout.
    const hal::Timestamp deadline = now + transition_timeout_;
    do {
      send_rpdo(cw::kEnableOperation | cw::kHalt, position_counts_, clock_.now());
      sdo_.pump(period_);
    } while (clock_.now() < deadline &&
             std::abs(velocity_.velocity_dps()) > config_.standstill_speed_dps);
  }
  send_rpdo(cw::kShutdown, position_counts_, clock_.now());
  transport_.send(canopen::nmt_frame(canopen::NmtCommand::enter_pre_operational, node_));
  spdlog::info("{}: shut down", node_text());
}

}  // namespace firetrack::drivers
