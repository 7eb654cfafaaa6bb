// Reading an axis's table: defaults, every key, and each kind of mistake
// naming the key and its line.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "firetrack/drivers/cia402/cia402_section.hpp"

namespace {

using namespace firetrack::drivers;
using firetrack::config::TomlDocument;
using testing::HasSubstr;

struct Read {
  Cia402AxisConfig config;
  std::vector<std::string> issues;
};

Read read(const std::string& text) {
  TomlDocument document = TomlDocument::parse(text, "test.toml");
  Read result;
  auto root = document.root();
  result.config = read_cia402_axis_section(root);
  for (const auto& issue : document.issues()) result.issues.push_back(issue.to_string());
  return result;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  return text;
}

const std::string kMinimal = R"(interface = "can0"
node_id = 2
counts_per_deg = 1000.0
)";

TEST(Cia402Config, MinimalTableTakesTheDefaults) {
  const Read result = read(kMinimal);
  ASSERT_TRUE(result.issues.empty()) << joined(result.issues);
  EXPECT_EQ(result.config.interface, "can0");
  EXPECT_EQ(result.config.node_id, 2);
  EXPECT_DOUBLE_EQ(result.config.counts_per_deg, 1000.0);
  EXPECT_DOUBLE_EQ(result.config.max_speed_dps, 60.0);
  EXPECT_DOUBLE_EQ(result.config.deceleration_dps2, result.config.acceleration_dps2);
  EXPECT_DOUBLE_EQ(result.config.quick_stop_deceleration_dps2,
                   2.0 * result.config.deceleration_dps2);
  EXPECT_EQ(result.config.pdo_mapping, PdoMapping::write);
  EXPECT_EQ(result.config.heartbeat_period_ms, 100);
  EXPECT_TRUE(validate(result.config).empty());
}

TEST(Cia402Config, EveryKeyIsRead) {
  const Read result = read(R"(interface = "can1"
node_id = 127
counts_per_deg = 2912.7
max_speed_dps = 45
acceleration_dps2 = 90
deceleration_dps2 = 80
quick_stop_deceleration_dps2 = 400
position_tolerance_deg = 0.02
position_window_time_ms = 5
standstill_speed_dps = 0.1
heartbeat_period_ms = 50
heartbeat_timeout_factor = 4
sdo_timeout_ms = 300
state_transition_timeout_ms = 1500
pdo_mapping = "preconfigured"
tpdo_event_timer_ms = 10
tpdo_inhibit_time_ms = 0.5
cycle_period_ms = 5
)");
  ASSERT_TRUE(result.issues.empty()) << joined(result.issues);
  const Cia402AxisConfig& c = result.config;
  EXPECT_EQ(c.interface, "can1");
  EXPECT_EQ(c.node_id, 127);
  EXPECT_DOUBLE_EQ(c.counts_per_deg, 2912.7);
  EXPECT_DOUBLE_EQ(c.max_speed_dps, 45.0);
  EXPECT_DOUBLE_EQ(c.acceleration_dps2, 90.0);
  EXPECT_DOUBLE_EQ(c.deceleration_dps2, 80.0);
  EXPECT_DOUBLE_EQ(c.quick_stop_deceleration_dps2, 400.0);
  EXPECT_DOUBLE_EQ(c.position_tolerance_deg, 0.02);
  EXPECT_EQ(c.position_window_time_ms, 5);
  EXPECT_DOUBLE_EQ(c.standstill_speed_dps, 0.1);
  EXPECT_EQ(c.heartbeat_period_ms, 50);
  EXPECT_DOUBLE_EQ(c.heartbeat_timeout_factor, 4.0);
  EXPECT_EQ(c.sdo_timeout_ms, 300);
  EXPECT_EQ(c.state_transition_timeout_ms, 1500);
  EXPECT_EQ(c.pdo_mapping, PdoMapping::preconfigured);
  EXPECT_EQ(c.tpdo_event_timer_ms, 10);
  EXPECT_DOUBLE_EQ(c.tpdo_inhibit_time_ms, 0.5);
  EXPECT_EQ(c.cycle_period_ms, 5);
}

TEST(Cia402Config, MissingRequiredKeysAreNamed) {
  const Read result = read("max_speed_dps = 30\n");
  const std::string text = joined(result.issues);
  EXPECT_THAT(text, HasSubstr("interface"));
  EXPECT_THAT(text, HasSubstr("node_id"));
  EXPECT_THAT(text, HasSubstr("counts_per_deg"));
}

TEST(Cia402Config, BadValuesNameTheKeyAndLine) {
  const Read result = read(R"(interface = "can0"
node_id = 0
counts_per_deg = -5
pdo_mapping = "guess"
heartbeat_timeout_factor = 1.0
sdo_timeout_ms = "fast"
)");
  const std::string text = joined(result.issues);
  EXPECT_THAT(text, HasSubstr("test.toml:2: node_id"));
  EXPECT_THAT(text, HasSubstr("test.toml:3: counts_per_deg"));
  EXPECT_THAT(text, HasSubstr("test.toml:4: pdo_mapping"));
  EXPECT_THAT(text, HasSubstr("test.toml:5: heartbeat_timeout_factor"));
  EXPECT_THAT(text, HasSubstr("test.toml:6: sdo_timeout_ms"));
}

TEST(Cia402Config, UnknownKeysAreRejected) {
  const Read result = read(kMinimal + "max_sped_dps = 30\n");
  ASSERT_EQ(result.issues.size(), 1u);
  EXPECT_THAT(result.issues[0], HasSubstr("test.toml:4: max_sped_dps"));
}

TEST(Cia402Config, CrossKeyRulesAreReportedAtTheirKey) {
  const Read result = read(kMinimal + R"(heartbeat_period_ms = 20
heartbeat_timeout_factor = 2
tpdo_event_timer_ms = 30
cycle_period_ms = 25
)");
  const std::string text = joined(result.issues);
  EXPECT_THAT(text, HasSubstr("test.toml:6: tpdo_event_timer_ms: must be under half"));
  EXPECT_THAT(text, HasSubstr("test.toml:7: cycle_period_ms"));

  const Read overflow = read(R"(interface = "can0"
node_id = 1
counts_per_deg = 1e9
max_speed_dps = 3000
)");
  EXPECT_THAT(joined(overflow.issues),
              HasSubstr("test.toml:4: max_speed_dps: times counts_per_deg"));

  const Read coarse = read(R"(interface = "can0"
node_id = 1
counts_per_deg = 10
position_tolerance_deg = 0.01
)");
  EXPECT_THAT(joined(coarse.issues), HasSubstr("test.toml:4: position_tolerance_deg"));
}

TEST(Cia402Config, ValidateChecksAStructBuiltInCode) {
  Cia402AxisConfig config;
  config.counts_per_deg = 0.0;
  config.node_id = 200;
  config.heartbeat_timeout_factor = 0.5;
  const std::string text = joined(validate(config));
  // The same ranges, and words, as the reader's.
  EXPECT_THAT(text, HasSubstr("counts_per_deg: must be greater than 0 and at most 1000000000 "
                              "(got 0)"));
  EXPECT_THAT(text, HasSubstr("node_id: must be at least 1 and at most 127 (got 200)"));
  EXPECT_THAT(text, HasSubstr("heartbeat_timeout_factor"));
  config.counts_per_deg = 100.0;
  config.node_id = 5;
  config.heartbeat_timeout_factor = 3.0;
  EXPECT_TRUE(validate(config).empty()) << joined(validate(config));
}

}  // namespace
