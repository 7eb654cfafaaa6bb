#include "modbus_link.hpp"

#include <modbus/modbus.h>
#include <poll.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <stdexcept>

namespace firetrack::drivers::modbus_detail {
namespace {

char parity_letter(SerialParity parity) {
  switch (parity) {
    case SerialParity::none:
      return 'N';
    case SerialParity::odd:
      return 'O';
    case SerialParity::even:
      break;
  }
  return 'E';
}

// libmodbus takes a timeout as seconds and microseconds.
void split_seconds(double seconds, std::uint32_t& whole_s, std::uint32_t& micro_s) {
  const double total_us = std::round(std::max(seconds, 1e-6) * 1e6);
  whole_s = static_cast<std::uint32_t>(total_us / 1e6);
  micro_s = static_cast<std::uint32_t>(total_us - static_cast<double>(whole_s) * 1e6);
}

std::string link_name(const ModbusBusConfig& config) {
  if (config.transport == ModbusTransport::rtu) return config.device;
  return config.host + ":" + std::to_string(config.port);
}

std::string registers_text(RegisterType type, int address, int count) {
  return std::to_string(count) + (type == RegisterType::input ? " input" : " holding") +
         (count == 1 ? " register" : " registers") + " at " + std::to_string(address);
}

}  // namespace

Failure classify_error(int error_number) {
  if (error_number == ETIMEDOUT) return Failure::timeout;
  if (error_number == EMBBADCRC) return Failure::crc_error;
  if (error_number >= EMBXILFUN && error_number <= EMBXGTAR) return Failure::exception;
  if (error_number == EMBBADDATA || error_number == EMBBADEXC || error_number == EMBUNKEXC ||
      error_number == EMBMDATA || error_number == EMBBADSLAVE) {
    return Failure::invalid_answer;
  }
  return Failure::transport;
}

std::string describe_exception(int exception_code) {
  const char* meaning = "unknown exception";
  switch (exception_code) {
    case MODBUS_EXCEPTION_ILLEGAL_FUNCTION:
      meaning = "illegal function";
      break;
    case MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS:
      meaning = "illegal data address";
      break;
    case MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE:
      meaning = "illegal data value";
      break;
    case MODBUS_EXCEPTION_SLAVE_OR_SERVER_FAILURE:
      meaning = "slave device failure";
      break;
    case MODBUS_EXCEPTION_ACKNOWLEDGE:
      meaning = "acknowledge";
      break;
    case MODBUS_EXCEPTION_SLAVE_OR_SERVER_BUSY:
      meaning = "slave device busy";
      break;
    case MODBUS_EXCEPTION_NEGATIVE_ACKNOWLEDGE:
      meaning = "negative acknowledge";
      break;
    case MODBUS_EXCEPTION_MEMORY_PARITY:
      meaning = "memory parity error";
      break;
    case MODBUS_EXCEPTION_GATEWAY_PATH:
      meaning = "gateway path unavailable";
      break;
    case MODBUS_EXCEPTION_GATEWAY_TARGET:
      meaning = "gateway target failed to respond";
      break;
    default:
      break;
  }
  return "exception " + std::to_string(exception_code) + " (" + meaning + ")";
}

void ModbusLink::ContextDeleter::operator()(_modbus* context) const { modbus_free(context); }

ModbusLink::ModbusLink(const ModbusBusConfig& config) : config_(config), name_(link_name(config)) {
  modbus_t* context = nullptr;
  if (config.transport == ModbusTransport::rtu) {
    context = modbus_new_rtu(config.device.c_str(), config.baud, parity_letter(config.parity),
                             config.data_bits, config.stop_bits);
  } else {
    // The _pi variant resolves host names and IPv6 as well as dotted quads.
    context = modbus_new_tcp_pi(config.host.c_str(), std::to_string(config.port).c_str());
  }
  if (context == nullptr) {
    throw std::invalid_argument("modbus: libmodbus refuses the settings for " + name_ + ": " +
                                modbus_strerror(errno));
  }
  context_.reset(context);
  std::uint32_t whole_s = 0;
  std::uint32_t micro_s = 0;
  split_seconds(config.response_timeout_s, whole_s, micro_s);
  modbus_set_response_timeout(context, whole_s, micro_s);
  // Zero: the whole answer must arrive within the response timeout.
  modbus_set_byte_timeout(context, 0, 0);
  modbus_set_error_recovery(context, MODBUS_ERROR_RECOVERY_NONE);
}

ModbusLink::~ModbusLink() { close(); }

bool ModbusLink::connect(std::string& error) {
  close();
  if (modbus_connect(context_.get()) == -1) {
    error = "cannot open " + name_ + ": " + modbus_strerror(errno);
    modbus_set_socket(context_.get(), -1);  // libmodbus has closed it
    return false;
  }
  if (config_.transport == ModbusTransport::rtu && config_.rs485_mode &&
      modbus_rtu_set_serial_mode(context_.get(), MODBUS_RTU_RS485) == -1 &&
      !rs485_refusal_logged_) {
    rs485_refusal_logged_ = true;
    spdlog::warn("modbus {}: the port refuses RS-485 mode ({}); using it as it is", name_,
                 modbus_strerror(errno));
  }
  connected_ = true;
  input_dirty_ = true;  // whatever the port held before is not ours
  return true;
}

void ModbusLink::close() {
  if (!connected_) return;
  modbus_close(context_.get());
  // Some libmodbus versions keep the closed descriptor's number, which a
  // second close would then take from whoever reuses it.
  modbus_set_socket(context_.get(), -1);
  connected_ = false;
}

void ModbusLink::count_failure(int error_number, ModbusRequestCounters& counters) const {
  switch (classify_error(error_number)) {
    case Failure::timeout:
      ++counters.timeouts;
      break;
    case Failure::crc_error:
      ++counters.crc_errors;
      break;
    case Failure::invalid_answer:
      ++counters.invalid_answers;
      break;
    case Failure::exception:
      switch (error_number - MODBUS_ENOBASE) {
        case MODBUS_EXCEPTION_ILLEGAL_FUNCTION:
          ++counters.illegal_function;
          break;
        case MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS:
          ++counters.illegal_data_address;
          break;
        case MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE:
          ++counters.illegal_data_value;
          break;
        case MODBUS_EXCEPTION_SLAVE_OR_SERVER_FAILURE:
          ++counters.slave_failure;
          break;
        default:
          ++counters.other_exceptions;
          break;
      }
      break;
    case Failure::transport:
    case Failure::none:
      ++counters.transport_errors;
      break;
  }
}

template <typename Request>
RequestResult ModbusLink::run(int unit_id, const std::string& what, int expected, Request request,
                              ModbusRequestCounters& counters) {
  // The poller names the drive; this says what went wrong with the request.
  const std::string& context_text = what;
  if (!connected_) {
    return {Failure::transport, context_text + ": not connected", true};
  }
  modbus_t* context = context_.get();
  if (modbus_set_slave(context, unit_id) == -1) {
    return {Failure::invalid_answer, context_text + ": unit id refused by libmodbus"};
  }
  RequestResult result;
  for (int attempt = 0; attempt <= config_.retries; ++attempt) {
    if (input_dirty_) {
      modbus_flush(context);
      input_dirty_ = false;
    }
    ++counters.requests;
    errno = 0;
    const int answered = request(context);
    if (answered == expected) {
      ++counters.good_answers;
      return {};
    }
    const int error_number = answered < 0 ? errno : EMBBADDATA;
    count_failure(error_number, counters);
    result.failure = classify_error(error_number);
    if (result.failure == Failure::exception) {
      result.message =
          context_text + ": the drive answers " + describe_exception(error_number - MODBUS_ENOBASE);
    } else if (result.failure == Failure::timeout) {
      result.message = context_text + ": no answer within " +
                       std::to_string(static_cast<int>(config_.response_timeout_s * 1000.0)) +
                       " ms";
    } else {
      result.message = context_text + ": " + modbus_strerror(error_number);
    }
    counters.last_error = result.message;
    // A drive that answered with an exception would answer the same again;
    // a failed port is reopened by the bus instead.
    if (result.failure == Failure::exception) break;
    if (result.failure == Failure::transport) {
      result.reopen = true;
      break;
    }
    // An answer to another transaction on a TCP stream means answers are
    // queued behind one another (a late one, or one held back by the
    // peer's TCP stack): a new connection starts clean, draining may not.
    if (result.failure == Failure::invalid_answer && config_.transport == ModbusTransport::tcp) {
      result.reopen = true;
      break;
    }
    drain_input();
  }
  return result;
}

// What follows a timeout or a damaged answer may be the late answer to this
// very request, still on its way: left in the input it would be taken for
// the answer to the next request, and that one's for the one after. So the
// input is emptied until it has stayed quiet for a moment.
void ModbusLink::drain_input() {
  const int fd = modbus_get_socket(context_.get());
  const double quiet_s = std::min(config_.response_timeout_s, 0.02);
  const int quiet_ms = std::max(1, static_cast<int>(quiet_s * 1000.0));
  // Bounded, so that a drive that keeps talking cannot hold the bus thread.
  for (int round = 0; round < 10; ++round) {
    modbus_flush(context_.get());
    pollfd input{fd, POLLIN, 0};
    if (fd < 0 || ::poll(&input, 1, quiet_ms) <= 0) break;
  }
  input_dirty_ = false;
}

RequestResult ModbusLink::read(int unit_id, RegisterType type, int address, int count,
                               std::uint16_t* words, ModbusRequestCounters& counters) {
  const std::string what = "read of " + registers_text(type, address, count);
  return run(
      unit_id, what, count,
      [&](modbus_t* context) {
        return type == RegisterType::input
                   ? modbus_read_input_registers(context, address, count, words)
                   : modbus_read_registers(context, address, count, words);
      },
      counters);
}

RequestResult ModbusLink::write(int unit_id, int address, const std::vector<std::uint16_t>& words,
                                bool single_register_function, ModbusRequestCounters& counters) {
  const int count = static_cast<int>(words.size());
  const std::string what = "write of " + registers_text(RegisterType::holding, address, count);
  if (count == 1 && single_register_function) {
    return run(
        unit_id, what, 1,
        [&](modbus_t* context) { return modbus_write_register(context, address, words[0]); },
        counters);
  }
  return run(
      unit_id, what, count,
      [&](modbus_t* context) {
        return modbus_write_registers(context, address, count, words.data());
      },
      counters);
}

}  // namespace firetrack::drivers::modbus_detail
