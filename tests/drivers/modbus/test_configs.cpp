#include "test_configs.hpp"

namespace firetrack::drivers::testing {
namespace {

// The simulated drive's control word: bit 0 enable, 1 start (edge),
// 2 halt, 3 fault reset (edge); status: 0 enabled, 1 in position,
// 2 fault, 3 moving, 4 limit.
void common(ModbusAxisConfig& axis, int unit_id, WordOrder order) {
  axis.name = "axis" + std::to_string(unit_id);
  axis.unit_id = unit_id;
  axis.word_order = order;
  axis.counts_per_deg = 1000.0;
  axis.speed_units_per_dps = 10.0;
  axis.max_speed_dps = 200.0;
  axis.travel_min_deg = -180.0;
  axis.travel_max_deg = 180.0;
  axis.in_position_tolerance_deg = 0.05;
  axis.enabled_bit = 0;
  axis.in_position_bit = 1;
  axis.fault_bit = 2;
  axis.moving_bit = 3;
  axis.limit_bit = 4;
  axis.enable_sequence = {0x00, 0x01};
  axis.disable_sequence = {0x00};
  axis.start_move_sequence = {0x01, 0x03};
  axis.halt_sequence = {0x05};
  axis.fault_reset_sequence = {0x00, 0x08, 0x00};
}

}  // namespace

ModbusAxisConfig compact_axis(int unit_id, WordOrder order) {
  ModbusAxisConfig axis;
  common(axis, unit_id, order);
  axis.status_word = {0, RegisterType::input};
  axis.actual_position = {1, RegisterType::input};
  axis.fault_code = RegisterRef{3, RegisterType::input};
  axis.control_word_register = 10;
  axis.target_position_register = 11;
  axis.speed_register = 13;
  axis.speed_words = 1;
  axis.use_write_single_register = true;
  return axis;
}

ModbusAxisConfig spread_axis(int unit_id, WordOrder order) {
  ModbusAxisConfig axis;
  common(axis, unit_id, order);
  axis.status_word = {20, RegisterType::holding};
  axis.actual_position = {30, RegisterType::holding};
  axis.fault_code = RegisterRef{40, RegisterType::holding};
  axis.control_word_register = 0;
  axis.target_position_register = 2;
  axis.speed_register = 6;
  axis.speed_words = 2;
  axis.use_write_single_register = false;
  return axis;
}

ModbusBusConfig tcp_bus(int port) {
  ModbusBusConfig bus;
  bus.transport = ModbusTransport::tcp;
  bus.host = "127.0.0.1";
  bus.port = port;
  bus.response_timeout_s = 0.2;
  bus.retries = 1;
  bus.poll_period_s = 0.01;
  bus.lost_after_failed_polls = 3;
  bus.lost_after_s = 3.0;
  bus.reconnect_min_s = 0.02;
  bus.reconnect_max_s = 0.1;
  return bus;
}

ModbusBusConfig rtu_bus(const std::string& device) {
  ModbusBusConfig bus = tcp_bus(502);
  bus.transport = ModbusTransport::rtu;
  bus.host.clear();
  bus.device = device;
  bus.baud = 115200;
  return bus;
}

}  // namespace firetrack::drivers::testing
