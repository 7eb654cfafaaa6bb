#pragma once
// What happened on the wire, counted per axis (per unit id) and per bus, for
// diagnostics and commissioning: every failed attempt is counted by its kind,
// so that a noisy line (CRC errors) tells itself apart from a drive that
// rejects a request (exceptions) or one that does not answer (timeouts).

#include <cstdint>
#include <string>

namespace firetrack::drivers {

struct ModbusRequestCounters {
  std::uint64_t requests = 0;  // attempts sent, retries included
  std::uint64_t good_answers = 0;
  std::uint64_t timeouts = 0;
  std::uint64_t crc_errors = 0;
  // Answers that arrived but do not fit the request: wrong length, unit,
  // function or transaction, garbage.
  std::uint64_t invalid_answers = 0;
  // Exception responses, by code.
  std::uint64_t illegal_function = 0;      // 1
  std::uint64_t illegal_data_address = 0;  // 2
  std::uint64_t illegal_data_value = 0;    // 3
  std::uint64_t slave_failure = 0;         // 4
  std::uint64_t other_exceptions = 0;      // acknowledge, busy, gateway, ...
  std::uint64_t transport_errors = 0;      // the port or connection failed
  std::uint64_t failed_polls = 0;          // poll cycles that did not complete
  std::string last_error;                  // the most recent failure, in words

  std::uint64_t exceptions() const {
    return illegal_function + illegal_data_address + illegal_data_value + slave_failure +
           other_exceptions;
  }
};

struct ModbusLinkCounters {
  bool connected = false;
  std::uint64_t connects = 0;          // successful opens of the port or connection
  std::uint64_t connect_failures = 0;  // opens that failed
  std::uint64_t disconnects = 0;       // closes after a failure or loss
  std::string last_error;
};

}  // namespace firetrack::drivers
