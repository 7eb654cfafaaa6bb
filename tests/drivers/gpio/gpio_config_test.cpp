// The [devices.gpio] reader: every role, the defaults, and the errors an
// integrator can make, each reported with its key and line.

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "firetrack/config/toml_reader.hpp"
#include "firetrack/drivers/gpio/gpio_section.hpp"

namespace firetrack::drivers {
namespace {

using config::ConfigIssue;
using config::TomlDocument;

using Roles = std::map<std::string, std::string>;

// The eight required roles, each on its own offset of gpiochip0.
Roles required_roles() {
  return {
      {"fire_alarm", "line_offset = 0"},     {"estop", "line_offset = 1"},
      {"water_flow", "line_offset = 2"},     {"valve", "line_offset = 3"},
      {"pump", "line_offset = 4"},           {"relay_fire_confirmed", "line_offset = 5"},
      {"relay_spraying", "line_offset = 6"}, {"relay_fault", "line_offset = 7"},
  };
}

std::string to_toml(const Roles& roles, const std::string& gpio_keys = "chip = \"gpiochip0\"") {
  std::string text = "[devices.gpio]\n" + gpio_keys + "\n";
  for (const auto& [role, body] : roles) text += "\n[devices.gpio." + role + "]\n" + body + "\n";
  return text;
}

struct ReadResult {
  GpioConfig config;
  std::vector<ConfigIssue> issues;
};

ReadResult read(const std::string& text) {
  TomlDocument document = TomlDocument::parse(text, "test.toml");
  ReadResult result;
  auto devices = document.root().required_table("devices");
  auto gpio = devices ? devices->required_table("gpio") : std::nullopt;
  if (gpio) result.config = read_gpio_section(*gpio);
  result.issues = document.issues();
  return result;
}

// The 1-based line of the first line of `text` containing `needle`.
int line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  int line = 1;
  for (std::size_t index = 0; index < at && index < text.size(); ++index) {
    if (text[index] == '\n') ++line;
  }
  return line;
}

// The one issue at `key`, failing the test where there is not exactly one.
ConfigIssue issue_at(const ReadResult& result, const std::string& key) {
  std::vector<ConfigIssue> found;
  for (const ConfigIssue& issue : result.issues) {
    if (issue.key == key) found.push_back(issue);
  }
  std::string all;
  for (const ConfigIssue& issue : result.issues) all += issue.to_string() + "\n";
  EXPECT_EQ(found.size(), 1u) << "issues:\n" << all;
  return found.empty() ? ConfigIssue{} : found.front();
}

TEST(GpioConfig, ReadsEveryRoleWithItsChipLineBiasAndInitialLevel) {
  Roles roles = required_roles();
  roles["fire_alarm"] = "line_name = \"FIRE_ALARM\"\nbias = \"pull_down\"";
  roles["water_flow"] = "chip = \"/dev/gpiochip1\"\nline_name = \"FLOW\"";
  roles["relay_fault"] = "line_offset = 7\ninitial = \"high\"";
  roles["filter_direction"] = "line_name = \"FILTER_DIR\"\ninitial = \"high\"";
  roles["filter_enable"] = "line_name = \"FILTER_EN\"";
  roles["filter_limit_in"] = "line_name = \"LIMIT_IN\"\nbias = \"pull_up\"";
  roles["filter_limit_out"] = "line_name = \"LIMIT_OUT\"";
  roles["filter"] =
      "mode = \"direction_enable\"\nin_level = \"low\"\nlimit_active_level = \"low\"\n"
      "travel_s = 0.4\nmargin_s = 0.1\npoll_ms = 5";
  const ReadResult result = read(to_toml(roles));
  ASSERT_TRUE(result.issues.empty()) << result.issues.front().to_string();
  const GpioConfig& config = result.config;

  EXPECT_EQ(config.fire_alarm.address, (LineAddress{"gpiochip0", std::string("FIRE_ALARM")}));
  EXPECT_EQ(config.fire_alarm.bias, LineBias::pull_down);
  EXPECT_EQ(config.estop.address, (LineAddress{"gpiochip0", 1u}));
  EXPECT_EQ(config.estop.bias, LineBias::as_is);
  EXPECT_EQ(config.water_flow.address, (LineAddress{"/dev/gpiochip1", std::string("FLOW")}));
  EXPECT_FALSE(config.valve.initial_high);
  EXPECT_TRUE(config.relay_fault.initial_high);
  ASSERT_TRUE(config.filter.has_value());
  EXPECT_EQ(config.filter->drive, FilterDrive::direction_enable);
  EXPECT_FALSE(config.filter->in_level_high);
  EXPECT_FALSE(config.filter->limit_active_high);
  EXPECT_DOUBLE_EQ(config.filter->travel_s, 0.4);
  EXPECT_DOUBLE_EQ(config.filter->margin_s, 0.1);
  EXPECT_DOUBLE_EQ(config.filter->poll_interval_s, 0.005);
  ASSERT_TRUE(config.filter_direction.has_value());
  EXPECT_TRUE(config.filter_direction->initial_high);
  ASSERT_TRUE(config.filter_limit_in.has_value());
  EXPECT_EQ(config.filter_limit_in->bias, LineBias::pull_up);
  EXPECT_FALSE(config.filter_select.has_value());
  EXPECT_TRUE(validate(config).empty());
}

TEST(GpioConfig, DefaultsAreLowOutputsUntouchedBiasAndNoFilter) {
  const ReadResult result = read(to_toml(required_roles()));
  ASSERT_TRUE(result.issues.empty()) << result.issues.front().to_string();
  EXPECT_FALSE(result.config.filter.has_value());
  EXPECT_FALSE(result.config.pump.initial_high);
  EXPECT_EQ(result.config.water_flow.bias, LineBias::as_is);
}

TEST(GpioConfig, FilterDefaultsAreSelectHighLevelsAndAQuarterSecondMargin) {
  Roles roles = required_roles();
  roles["filter"] = "travel_s = 0.3";
  roles["filter_select"] = "line_offset = 8";
  const ReadResult result = read(to_toml(roles));
  ASSERT_TRUE(result.issues.empty()) << result.issues.front().to_string();
  ASSERT_TRUE(result.config.filter.has_value());
  EXPECT_EQ(result.config.filter->drive, FilterDrive::select);
  EXPECT_TRUE(result.config.filter->in_level_high);
  EXPECT_TRUE(result.config.filter->limit_active_high);
  EXPECT_DOUBLE_EQ(result.config.filter->margin_s, 0.25);
  EXPECT_DOUBLE_EQ(result.config.filter->poll_interval_s, 0.002);
}

TEST(GpioConfig, ALineGivenByNameAndByOffsetIsAnErrorAtItsLine) {
  Roles roles = required_roles();
  roles["valve"] = "line_name = \"VALVE\"\nline_offset = 3";
  const std::string text = to_toml(roles);
  const ConfigIssue issue = issue_at(read(text), "devices.gpio.valve.line_offset");
  EXPECT_EQ(issue.file, "test.toml");
  EXPECT_EQ(issue.line, line_of(text, "line_offset = 3"));
  EXPECT_NE(issue.message.find("not both"), std::string::npos) << issue.message;
}

TEST(GpioConfig, ALineWithNeitherNameNorOffsetIsAnError) {
  Roles roles = required_roles();
  roles["pump"] = "bias = \"as_is\"";
  const std::string text = to_toml(roles);
  const ReadResult result = read(text);
  // An output has no bias: that is an unknown key as well.
  const ConfigIssue issue = issue_at(result, "devices.gpio.pump");
  EXPECT_EQ(issue.line, line_of(text, "[devices.gpio.pump]"));
  EXPECT_NE(issue.message.find("line_name"), std::string::npos) << issue.message;
  EXPECT_EQ(issue_at(result, "devices.gpio.pump.bias").message, "unknown key");
}

TEST(GpioConfig, AnOffsetMustBeAWholeNumberInRange) {
  Roles roles = required_roles();
  roles["valve"] = "line_offset = \"three\"";
  roles["pump"] = "line_offset = -4";
  const std::string text = to_toml(roles);
  const ReadResult result = read(text);
  const ConfigIssue text_offset = issue_at(result, "devices.gpio.valve.line_offset");
  EXPECT_EQ(text_offset.line, line_of(text, "line_offset = \"three\""));
  EXPECT_NE(text_offset.message.find("whole number"), std::string::npos);
  const ConfigIssue negative = issue_at(result, "devices.gpio.pump.line_offset");
  EXPECT_EQ(negative.line, line_of(text, "line_offset = -4"));
  EXPECT_NE(negative.message.find("at least 0"), std::string::npos);
}

TEST(GpioConfig, AMissingRoleIsAnError) {
  Roles roles = required_roles();
  roles.erase("estop");
  const ConfigIssue issue = issue_at(read(to_toml(roles)), "devices.gpio.estop");
  EXPECT_NE(issue.message.find("missing"), std::string::npos);
}

TEST(GpioConfig, AChipIsNeededHereOrInTheEnclosingTable) {
  const std::string text = to_toml(required_roles(), "");
  const ReadResult result = read(text);
  const ConfigIssue issue = issue_at(result, "devices.gpio.valve.chip");
  EXPECT_EQ(issue.line, line_of(text, "[devices.gpio.valve]"));
  EXPECT_NE(issue.message.find("devices.gpio"), std::string::npos) << issue.message;
}

TEST(GpioConfig, TwoRolesOnTheSameLineAreAnErrorAtTheSecond) {
  Roles roles = required_roles();
  roles["valve"] = "line_offset = 1";                       // the e-stop's
  roles["pump"] = "chip = \"gpiochip1\"\nline_offset = 1";  // another chip: fine
  const std::string text = to_toml(roles);
  const ReadResult result = read(text);
  const ConfigIssue issue = issue_at(result, "devices.gpio.valve");
  EXPECT_EQ(issue.line, line_of(text, "[devices.gpio.valve]"));
  EXPECT_NE(issue.message.find("same line as estop"), std::string::npos) << issue.message;
  EXPECT_EQ(result.issues.size(), 1u);
}

TEST(GpioConfig, ALimitSwitchForOneEndOnlyIsAnError) {
  Roles roles = required_roles();
  roles["filter"] = "travel_s = 0.3";
  roles["filter_select"] = "line_offset = 8";
  roles["filter_limit_in"] = "line_offset = 9";
  const std::string text = to_toml(roles);
  const ConfigIssue issue = issue_at(read(text), "devices.gpio.filter_limit_in");
  EXPECT_EQ(issue.line, line_of(text, "[devices.gpio.filter_limit_in]"));
  EXPECT_NE(issue.message.find("both ends or at neither"), std::string::npos) << issue.message;
}

TEST(GpioConfig, TheFilterModeNeedsItsOwnLinesAndNoOthers) {
  Roles roles = required_roles();
  roles["filter"] = "mode = \"direction_enable\"\ntravel_s = 0.3";
  roles["filter_select"] = "line_offset = 8";
  roles["filter_direction"] = "line_offset = 9";
  const std::string text = to_toml(roles);
  const ReadResult result = read(text);
  const ConfigIssue unused = issue_at(result, "devices.gpio.filter_select");
  EXPECT_NE(unused.message.find("not used with mode = \"direction_enable\""), std::string::npos);
  const ConfigIssue missing = issue_at(result, "devices.gpio.filter");
  EXPECT_EQ(missing.line, line_of(text, "[devices.gpio.filter]"));
  EXPECT_NE(missing.message.find("needs the line filter_enable"), std::string::npos)
      << missing.message;
}

TEST(GpioConfig, FilterLinesWithoutAFilterTableAreAnError) {
  Roles roles = required_roles();
  roles["filter_select"] = "line_offset = 8";
  const ConfigIssue issue = issue_at(read(to_toml(roles)), "devices.gpio.filter_select");
  EXPECT_NE(issue.message.find("no [filter] table"), std::string::npos) << issue.message;
}

TEST(GpioConfig, BadFilterValuesAreReportedAtTheirKeys) {
  Roles roles = required_roles();
  roles["filter"] = "mode = \"pwm\"\ntravel_s = -1\nmargin_s = \"lots\"\npoll_ms = 0";
  roles["filter_select"] = "line_offset = 8";
  const std::string text = to_toml(roles);
  const ReadResult result = read(text);
  EXPECT_EQ(issue_at(result, "devices.gpio.filter.mode").line, line_of(text, "mode = \"pwm\""));
  EXPECT_EQ(issue_at(result, "devices.gpio.filter.travel_s").line, line_of(text, "travel_s"));
  EXPECT_EQ(issue_at(result, "devices.gpio.filter.margin_s").line, line_of(text, "margin_s"));
  EXPECT_EQ(issue_at(result, "devices.gpio.filter.poll_ms").line, line_of(text, "poll_ms"));
}

TEST(GpioConfig, TheTravelTimeIsRequired) {
  Roles roles = required_roles();
  roles["filter"] = "mode = \"select\"";
  roles["filter_select"] = "line_offset = 8";
  const ConfigIssue issue = issue_at(read(to_toml(roles)), "devices.gpio.filter.travel_s");
  EXPECT_NE(issue.message.find("missing"), std::string::npos);
}

TEST(GpioConfig, TheMotorEnableCannotStartHigh) {
  Roles roles = required_roles();
  roles["filter"] = "mode = \"direction_enable\"\ntravel_s = 0.3";
  roles["filter_direction"] = "line_offset = 8";
  roles["filter_enable"] = "line_offset = 9\ninitial = \"high\"";
  const ConfigIssue issue = issue_at(read(to_toml(roles)), "devices.gpio.filter_enable.initial");
  EXPECT_NE(issue.message.find("must be \"low\""), std::string::npos);
}

TEST(GpioConfig, AnActiveLowFlagIsAnUnknownKey) {
  // Levels stay electrical: the control code applies the active level.
  Roles roles = required_roles();
  roles["estop"] = "line_offset = 1\nactive_low = true";
  roles["valve"] = "line_offset = 3\ninitial = \"on\"";
  const std::string text = to_toml(roles);
  const ReadResult result = read(text);
  const ConfigIssue unknown = issue_at(result, "devices.gpio.estop.active_low");
  EXPECT_EQ(unknown.message, "unknown key");
  EXPECT_EQ(unknown.line, line_of(text, "active_low"));
  EXPECT_NE(issue_at(result, "devices.gpio.valve.initial").message.find("\"low\", \"high\""),
            std::string::npos);
}

TEST(GpioConfig, UnknownTablesAndKeysInTheGpioTableAreReported) {
  const ReadResult result =
      read(to_toml(required_roles(),
                   "chip = \"gpiochip0\"\nconsumer = \"me\"\n[devices.gpio.horn]\n"
                   "line_offset = 12"));
  EXPECT_EQ(issue_at(result, "devices.gpio.consumer").message, "unknown key");
  EXPECT_EQ(issue_at(result, "devices.gpio.horn").message, "unknown table");
}

GpioConfig sound_config() {
  GpioConfig config;
  GpioLine* lines[] = {&config.fire_alarm,     &config.estop,      &config.water_flow,
                       &config.valve,          &config.pump,       &config.relay_fire_confirmed,
                       &config.relay_spraying, &config.relay_fault};
  unsigned int offset = 0;
  for (GpioLine* line : lines) line->address = {"gpiochip0", offset++};
  return config;
}

TEST(GpioConfigValidate, ASoundConfigHasNoProblems) {
  EXPECT_TRUE(validate(sound_config()).empty());
}

TEST(GpioConfigValidate, NamesEveryProblemWithItsRole) {
  GpioConfig config = sound_config();
  config.pump.address = config.valve.address;
  config.estop.address.chip.clear();
  config.water_flow.address.line = std::string();
  config.filter = FilterSettings{};
  config.filter->travel_s = -0.5;
  config.filter_select = GpioLine{{"gpiochip0", 20u}};
  config.filter_limit_out = GpioLine{{"gpiochip0", 21u}};
  const std::vector<std::string> problems = validate(config);
  const std::vector<std::string> expected_starts{
      "estop: the chip is empty", "water_flow: the line name is empty", "filter.travel_s: must be",
      "pump: uses the same line as valve", "filter_limit_out: limit switches go at both ends"};
  ASSERT_EQ(problems.size(), expected_starts.size());
  for (std::size_t index = 0; index < problems.size(); ++index) {
    EXPECT_EQ(problems[index].rfind(expected_starts[index], 0), 0u) << problems[index];
  }
}

}  // namespace
}  // namespace firetrack::drivers
