// Reading the Modbus bus and axis tables: every key, the defaults, and bad
// values reported with their key and line.

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "firetrack/config/toml_reader.hpp"
#include "firetrack/drivers/modbus/modbus_bus.hpp"
#include "firetrack/drivers/modbus/modbus_section.hpp"
#include "firetrack/hal/monotonic_clock.hpp"

namespace firetrack::drivers {
namespace {

using config::ConfigIssue;
using config::TomlDocument;

struct ReadBus {
  ModbusBusConfig bus;
  std::vector<ConfigIssue> issues;
};

struct ReadAxis {
  ModbusAxisConfig axis;
  std::vector<ConfigIssue> issues;
};

ReadBus read_bus(const std::string& text) {
  TomlDocument document = TomlDocument::parse(text, "test.toml");
  EXPECT_TRUE(document.parsed());
  auto table = document.root().required_table("bus");
  ReadBus result;
  if (table) result.bus = read_modbus_bus_section(*table);
  result.issues = document.issues();
  return result;
}

ReadAxis read_axis(const std::string& text) {
  TomlDocument document = TomlDocument::parse(text, "test.toml");
  EXPECT_TRUE(document.parsed());
  auto table = document.root().required_table("azimuth");
  ReadAxis result;
  if (table) result.axis = read_modbus_axis_section(*table);
  result.issues = document.issues();
  return result;
}

// The one issue at `key`, or a failure listing what was reported.
const ConfigIssue* issue_at(const std::vector<ConfigIssue>& issues, const std::string& key) {
  const ConfigIssue* found = nullptr;
  for (const ConfigIssue& issue : issues) {
    if (issue.key != key) continue;
    EXPECT_EQ(found, nullptr) << "two issues at " << key;
    found = &issue;
  }
  if (found == nullptr) {
    std::string all;
    for (const ConfigIssue& issue : issues) all += issue.to_string() + "\n";
    ADD_FAILURE() << "no issue at " << key << "; issues:\n" << all;
  }
  return found;
}

const std::string kAxisTable = R"([azimuth]
unit_id = 3
control_word_register = 0x6040
status_word_register = 0x6041
status_word_register_type = "input"
target_position_register = 0x607A
actual_position_register = 0x6064
actual_position_register_type = "input"
speed_register = 0x6081
speed_words = 2
fault_code_register = 0x603F
fault_code_register_type = "input"
word_order = "low_first"
counts_per_deg = 1456.355
speed_units_per_dps = 2.5
max_speed_dps = 45.0
travel_min_deg = -170.0
travel_max_deg = 170.0
in_position_tolerance_deg = 0.02
enabled_bit = 2
in_position_bit = 10
fault_bit = 3
moving_bit = 14
limit_bit = 11
enable_sequence = [0x06, 0x07, 0x0F]
disable_sequence = [0x06]
start_move_sequence = [0x0F, 0x1F]
halt_sequence = [0x10F]
fault_reset_sequence = [0x00, 0x80]
sequence_step_delay_s = 0.005
use_write_single_register = false
)";

TEST(ModbusConfig, ReadsAnRtuBusWithEveryKey) {
  const ReadBus read = read_bus(R"([bus]
transport = "rtu"
device = "/dev/ttyUSB0"
baud = 115200
parity = "none"
data_bits = 8
stop_bits = 2
rs485_mode = true
response_timeout_s = 0.05
retries = 2
poll_period_s = 0.01
lost_after_failed_polls = 5
lost_after_s = 0.3
reconnect_min_s = 0.1
reconnect_max_s = 2.0
)");
  ASSERT_TRUE(read.issues.empty()) << read.issues.front().to_string();
  const ModbusBusConfig& bus = read.bus;
  EXPECT_EQ(bus.transport, ModbusTransport::rtu);
  EXPECT_EQ(bus.device, "/dev/ttyUSB0");
  EXPECT_EQ(bus.baud, 115200);
  EXPECT_EQ(bus.parity, SerialParity::none);
  EXPECT_EQ(bus.data_bits, 8);
  EXPECT_EQ(bus.stop_bits, 2);
  EXPECT_TRUE(bus.rs485_mode);
  EXPECT_DOUBLE_EQ(bus.response_timeout_s, 0.05);
  EXPECT_EQ(bus.retries, 2);
  EXPECT_DOUBLE_EQ(bus.poll_period_s, 0.01);
  EXPECT_EQ(bus.lost_after_failed_polls, 5);
  EXPECT_DOUBLE_EQ(bus.lost_after_s, 0.3);
  EXPECT_DOUBLE_EQ(bus.reconnect_min_s, 0.1);
  EXPECT_DOUBLE_EQ(bus.reconnect_max_s, 2.0);
  EXPECT_TRUE(validate(bus).empty());
}

TEST(ModbusConfig, ReadsATcpBusWithDefaults) {
  const ReadBus read = read_bus(R"([bus]
transport = "tcp"
host = "192.168.10.20"
)");
  ASSERT_TRUE(read.issues.empty()) << read.issues.front().to_string();
  const ModbusBusConfig defaults;
  EXPECT_EQ(read.bus.transport, ModbusTransport::tcp);
  EXPECT_EQ(read.bus.host, "192.168.10.20");
  EXPECT_EQ(read.bus.port, 502);
  EXPECT_DOUBLE_EQ(read.bus.response_timeout_s, defaults.response_timeout_s);
  EXPECT_EQ(read.bus.retries, defaults.retries);
  EXPECT_EQ(read.bus.lost_after_failed_polls, defaults.lost_after_failed_polls);
}

TEST(ModbusConfig, NamesTheKeyAndLineOfBadBusValues) {
  const ReadBus read = read_bus(R"([bus]
transport = "rtu"
device = "/dev/ttyUSB0"
baud = 12345
parity = "mark"
retries = 20
response_timeout_s = -1.0
reconnect_min_s = 3.0
reconnect_max_s = 1.0
colour = "red"
)");
  EXPECT_EQ(read.issues.size(), 6U);
  if (const ConfigIssue* issue = issue_at(read.issues, "bus.baud")) {
    EXPECT_EQ(issue->file, "test.toml");
    EXPECT_EQ(issue->line, 4);
    EXPECT_NE(issue->message.find("115200"), std::string::npos) << issue->message;
  }
  if (const ConfigIssue* issue = issue_at(read.issues, "bus.parity")) {
    EXPECT_EQ(issue->line, 5);
  }
  if (const ConfigIssue* issue = issue_at(read.issues, "bus.retries")) {
    EXPECT_EQ(issue->line, 6);
  }
  if (const ConfigIssue* issue = issue_at(read.issues, "bus.response_timeout_s")) {
    EXPECT_EQ(issue->line, 7);
  }
  if (const ConfigIssue* issue = issue_at(read.issues, "bus.reconnect_max_s")) {
    EXPECT_EQ(issue->line, 9);
    EXPECT_NE(issue->message.find("reconnect_min_s"), std::string::npos) << issue->message;
  }
  if (const ConfigIssue* issue = issue_at(read.issues, "bus.colour")) {
    EXPECT_EQ(issue->line, 10);
    EXPECT_EQ(issue->message, "unknown key");
  }
}

TEST(ModbusConfig, WantsTheTransportAndItsAddress) {
  const ReadBus missing = read_bus("[bus]\nbaud = 9600\n");
  EXPECT_NE(issue_at(missing.issues, "bus.transport"), nullptr);
  if (const ConfigIssue* issue = issue_at(missing.issues, "bus.device")) {
    EXPECT_EQ(issue->message, "required key is missing");
  }
  const ReadBus tcp = read_bus("[bus]\ntransport = \"tcp\"\nport = 1502\n");
  EXPECT_EQ(tcp.issues.size(), 1U);
  if (const ConfigIssue* issue = issue_at(tcp.issues, "bus.host")) {
    EXPECT_EQ(issue->message, "required key is missing");
  }
}

TEST(ModbusConfig, NamesKeysOfTheOtherTransportAsMisplaced) {
  const ReadBus read = read_bus(R"([bus]
transport = "tcp"
host = "10.0.0.7"
baud = 9600
)");
  ASSERT_EQ(read.issues.size(), 1U);
  if (const ConfigIssue* issue = issue_at(read.issues, "bus.baud")) {
    EXPECT_EQ(issue->line, 4);
    EXPECT_EQ(issue->message, "applies only to transport = \"rtu\"");
  }
}

TEST(ModbusConfig, ReadsAnAxisWithEveryKey) {
  const ReadAxis read = read_axis(kAxisTable);
  ASSERT_TRUE(read.issues.empty()) << read.issues.front().to_string();
  const ModbusAxisConfig& axis = read.axis;
  EXPECT_EQ(axis.name, "azimuth");
  EXPECT_EQ(axis.unit_id, 3);
  EXPECT_EQ(axis.control_word_register, 0x6040);
  EXPECT_EQ(axis.status_word.address, 0x6041);
  EXPECT_EQ(axis.status_word.type, RegisterType::input);
  EXPECT_EQ(axis.target_position_register, 0x607A);
  EXPECT_EQ(axis.actual_position.address, 0x6064);
  EXPECT_EQ(axis.actual_position.type, RegisterType::input);
  EXPECT_EQ(axis.speed_register, 0x6081);
  EXPECT_EQ(axis.speed_words, 2);
  ASSERT_TRUE(axis.fault_code.has_value());
  EXPECT_EQ(axis.fault_code->address, 0x603F);
  EXPECT_EQ(axis.fault_code->type, RegisterType::input);
  EXPECT_EQ(axis.word_order, WordOrder::low_first);
  EXPECT_DOUBLE_EQ(axis.counts_per_deg, 1456.355);
  EXPECT_DOUBLE_EQ(axis.speed_units_per_dps, 2.5);
  EXPECT_DOUBLE_EQ(axis.max_speed_dps, 45.0);
  EXPECT_DOUBLE_EQ(axis.travel_min_deg, -170.0);
  EXPECT_DOUBLE_EQ(axis.travel_max_deg, 170.0);
  EXPECT_DOUBLE_EQ(axis.in_position_tolerance_deg, 0.02);
  EXPECT_EQ(axis.enabled_bit, 2);
  EXPECT_EQ(axis.in_position_bit, 10);
  EXPECT_EQ(axis.fault_bit, 3);
  EXPECT_EQ(axis.moving_bit, 14);
  EXPECT_EQ(axis.limit_bit, 11);
  EXPECT_EQ(axis.enable_sequence, (std::vector<std::uint16_t>{0x06, 0x07, 0x0F}));
  EXPECT_EQ(axis.disable_sequence, (std::vector<std::uint16_t>{0x06}));
  EXPECT_EQ(axis.start_move_sequence, (std::vector<std::uint16_t>{0x0F, 0x1F}));
  EXPECT_EQ(axis.halt_sequence, (std::vector<std::uint16_t>{0x10F}));
  EXPECT_EQ(axis.fault_reset_sequence, (std::vector<std::uint16_t>{0x00, 0x80}));
  EXPECT_DOUBLE_EQ(axis.sequence_step_delay_s, 0.005);
  EXPECT_FALSE(axis.use_write_single_register);
  EXPECT_TRUE(validate(axis).empty());
}

TEST(ModbusConfig, LeavesOptionalAxisKeysAtTheirDefaults) {
  std::string text = kAxisTable;
  for (const char* key :
       {"fault_code_register = 0x603F\n", "fault_code_register_type = \"input\"\n",
        "moving_bit = 14\n", "limit_bit = 11\n", "word_order = \"low_first\"\n",
        "speed_words = 2\n", "status_word_register_type = \"input\"\n"}) {
    text.erase(text.find(key), std::string(key).size());
  }
  const ReadAxis read = read_axis(text);
  ASSERT_TRUE(read.issues.empty()) << read.issues.front().to_string();
  EXPECT_FALSE(read.axis.fault_code.has_value());
  EXPECT_FALSE(read.axis.moving_bit.has_value());
  EXPECT_FALSE(read.axis.limit_bit.has_value());
  EXPECT_EQ(read.axis.word_order, WordOrder::high_first);
  EXPECT_EQ(read.axis.speed_words, 1);
  EXPECT_EQ(read.axis.status_word.type, RegisterType::holding);
}

std::string replaced(std::string text, const std::string& line, const std::string& with) {
  const std::size_t at = text.find(line);
  EXPECT_NE(at, std::string::npos) << line;
  return text.replace(at, line.size(), with);
}

TEST(ModbusConfig, NamesTheKeyAndLineOfBadAxisValues) {
  std::string text = replaced(kAxisTable, "unit_id = 3", "unit_id = 300");
  text = replaced(text, "enable_sequence = [0x06, 0x07, 0x0F]", "enable_sequence = [6, 7.5]");
  text = replaced(text, "halt_sequence = [0x10F]", "halt_sequence = [70000]");
  text = replaced(text, "word_order = \"low_first\"", "word_order = \"middle_endian\"");
  text = replaced(text, "fault_bit = 3", "fault_bit = 2");  // also enabled_bit
  const ReadAxis read = read_axis(text);
  EXPECT_EQ(read.issues.size(), 5U);
  if (const ConfigIssue* issue = issue_at(read.issues, "azimuth.unit_id")) {
    EXPECT_EQ(issue->line, 2);
  }
  if (const ConfigIssue* issue = issue_at(read.issues, "azimuth.enable_sequence")) {
    EXPECT_EQ(issue->line, 25);
    EXPECT_NE(issue->message.find("element 2 must be a whole number"), std::string::npos)
        << issue->message;
  }
  if (const ConfigIssue* issue = issue_at(read.issues, "azimuth.halt_sequence")) {
    EXPECT_EQ(issue->line, 28);
  }
  if (const ConfigIssue* issue = issue_at(read.issues, "azimuth.word_order")) {
    EXPECT_EQ(issue->line, 13);
  }
  if (const ConfigIssue* issue = issue_at(read.issues, "azimuth.fault_bit")) {
    EXPECT_EQ(issue->line, 22);
    EXPECT_NE(issue->message.find("enabled_bit"), std::string::npos) << issue->message;
  }
}

TEST(ModbusConfig, ListsEveryMissingRequiredAxisKey) {
  const ReadAxis read = read_axis("[azimuth]\nunit_id = 1\n");
  for (const char* key :
       {"control_word_register", "status_word_register", "target_position_register",
        "actual_position_register", "speed_register", "counts_per_deg", "speed_units_per_dps",
        "enabled_bit", "in_position_bit", "fault_bit", "enable_sequence", "disable_sequence",
        "start_move_sequence", "halt_sequence", "fault_reset_sequence"}) {
    if (const ConfigIssue* issue = issue_at(read.issues, std::string("azimuth.") + key)) {
      EXPECT_EQ(issue->message, "required key is missing");
      EXPECT_EQ(issue->line, 1);
    }
  }
  EXPECT_EQ(read.issues.size(), 15U);
}

TEST(ModbusConfig, RefusesRegistersThatOverlapAndCountsThatOverflow) {
  std::string text = replaced(kAxisTable, "speed_register = 0x6081", "speed_register = 0x607B");
  text = replaced(text, "counts_per_deg = 1456.355", "counts_per_deg = 20000000.0");
  const ReadAxis read = read_axis(text);
  EXPECT_EQ(read.issues.size(), 2U);
  if (const ConfigIssue* issue = issue_at(read.issues, "azimuth.speed_register")) {
    EXPECT_NE(issue->message.find("target_position_register"), std::string::npos) << issue->message;
  }
  if (const ConfigIssue* issue = issue_at(read.issues, "azimuth.counts_per_deg")) {
    EXPECT_NE(issue->message.find("32-bit"), std::string::npos) << issue->message;
  }
}

TEST(ModbusConfig, ChecksTheAxesSharingABus) {
  ModbusBusConfig bus;
  bus.device = "/dev/ttyUSB0";
  const ReadAxis read = read_axis(kAxisTable);
  ModbusAxisConfig first = read.axis;
  ModbusAxisConfig second = read.axis;
  second.name = "elevation";
  const std::vector<std::string> duplicate = validate(bus, {first, second});
  ASSERT_EQ(duplicate.size(), 1U);
  EXPECT_NE(duplicate[0].find("elevation.unit_id"), std::string::npos) << duplicate[0];
  second.unit_id = 0;  // the broadcast address on a serial line
  const std::vector<std::string> broadcast = validate(bus, {first, second});
  ASSERT_EQ(broadcast.size(), 1U);
  EXPECT_NE(broadcast[0].find("1 to 247"), std::string::npos) << broadcast[0];
  second.unit_id = 4;
  EXPECT_TRUE(validate(bus, {first, second}).empty());
}

TEST(ModbusConfig, TheBusRefusesInvalidSettingsBeforeStarting) {
  ModbusBusConfig bus;    // RTU without a device
  ModbusAxisConfig axis;  // no command sequences
  try {
    const hal::MonotonicClock clock;
    ModbusBus refused(bus, {axis}, clock);
    FAIL() << "the bus started with invalid settings";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("device"), std::string::npos) << message;
    EXPECT_NE(message.find("axis.enable_sequence"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace firetrack::drivers
