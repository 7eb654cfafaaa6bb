// The one reader of descriptors: a key absent keeps the struct's default, a
// key wrong is reported at its line and keeps it too, required and retired
// keys are named, paths are anchored, and the same descriptors check a
// struct built in code and describe the keys.

#include "firetrack/config/read_keys.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace firetrack::config {
namespace {

using testing::HasSubstr;

enum class Mode { slow, fast };

struct Settings {
  double speed_dps = 30.0;
  int count = 4;
  bool enabled = false;
  Mode mode = Mode::slow;
  std::string name = "axis";
  std::filesystem::path file = "/var/lib/state.json";
  std::vector<double> offsets_m = {0.0, 0.0};
  std::vector<double> words;
  double required_m = 1.0;  // a placeholder: the file must give it
};

Keys<Settings> settings_keys() {
  return {
      number("speed_dps", &Settings::speed_dps, NumberRange::positive(360.0), "deg/s", "speed"),
      integer("count", &Settings::count, 1, 10, "", "count"),
      boolean("enabled", &Settings::enabled, "on"),
      choice("mode", &Settings::mode, {{"slow", Mode::slow}, {"fast", Mode::fast}}, "mode"),
      text("name", &Settings::name, "name"),
      path("file", &Settings::file, "file"),
      numbers("offsets_m", &Settings::offsets_m, 2, NumberRange::between(-1.0, 1.0), "m", "xy"),
      whole_numbers<Settings>(
          "words", [](const Settings& settings) { return settings.words; },
          [](Settings& settings, const std::vector<double>& words) { settings.words = words; }, 0,
          65535, "words"),
      number("required_m", &Settings::required_m, NumberRange::positive(10.0), "m", "needed")
          .required(),
      retired<Settings>("old_speed", "replaced by speed_dps"),
  };
}

struct Read {
  Settings settings;
  std::vector<ConfigIssue> issues;
  std::string text() const {
    std::string all;
    for (const ConfigIssue& issue : issues) all += issue.to_string() + "\n";
    return all;
  }
};

Read read(const std::string& toml) {
  TomlDocument document = TomlDocument::parse(toml, "t.toml");
  Read result;
  if (auto table = document.root().required_table("axis")) {
    read_section(*table, Tables<Settings>{{"", "", settings_keys()}}, result.settings, "/etc/site");
  }
  result.issues = document.issues();
  return result;
}

TEST(ReadKeys, AbsentKeysKeepTheStructsDefaults) {
  const Read result = read("[axis]\nrequired_m = 1.0\n");
  EXPECT_TRUE(result.issues.empty()) << result.text();
  const Settings defaults;
  EXPECT_EQ(result.settings.speed_dps, defaults.speed_dps);
  EXPECT_EQ(result.settings.count, defaults.count);
  EXPECT_EQ(result.settings.mode, Mode::slow);
  EXPECT_EQ(result.settings.file, defaults.file);
  EXPECT_EQ(result.settings.required_m, 1.0);
  EXPECT_EQ(read("[axis]\nrequired_m = 3.0\n").settings.required_m, 3.0);
}

TEST(ReadKeys, EveryKindIsRead) {
  const Read result = read(R"([axis]
speed_dps = 90
count = 7
enabled = true
mode = "fast"
name = "elevation"
file = "state/map.json"
offsets_m = [0.5, -0.25]
words = [6, 7, 15]
required_m = 2.5
)");
  ASSERT_TRUE(result.issues.empty()) << result.text();
  EXPECT_EQ(result.settings.speed_dps, 90.0);
  EXPECT_EQ(result.settings.count, 7);
  EXPECT_TRUE(result.settings.enabled);
  EXPECT_EQ(result.settings.mode, Mode::fast);
  EXPECT_EQ(result.settings.name, "elevation");
  // A relative path is taken from the configuration's folder.
  EXPECT_EQ(result.settings.file, std::filesystem::path("/etc/site/state/map.json"));
  EXPECT_EQ(result.settings.offsets_m, (std::vector<double>{0.5, -0.25}));
  EXPECT_EQ(result.settings.words, (std::vector<double>{6, 7, 15}));
}

TEST(ReadKeys, WrongValuesAreReportedAtTheirLinesAndKeepTheDefaults) {
  const Read result = read(R"([axis]
speed_dps = 400
count = 2.5
mode = "medium"
file = ""
offsets_m = [0.5]
words = [6, 7.5]
old_speed = 3
colour = "red"
)");
  const std::string text = result.text();
  EXPECT_THAT(text, HasSubstr("t.toml:2: axis.speed_dps: must be greater than 0 and at most 360 "
                              "(got 400)"));
  EXPECT_THAT(text, HasSubstr("t.toml:3: axis.count: must be a whole number"));
  EXPECT_THAT(text, HasSubstr("t.toml:4: axis.mode: must be one of \"slow\", \"fast\" (got "
                              "\"medium\")"));
  EXPECT_THAT(text, HasSubstr("t.toml:5: axis.file: must not be empty"));
  EXPECT_THAT(text, HasSubstr("t.toml:6: axis.offsets_m: must have exactly 2 numbers (got 1)"));
  EXPECT_THAT(text, HasSubstr("t.toml:7: axis.words: element 2 must be a whole number (got 7.5)"));
  EXPECT_THAT(text, HasSubstr("t.toml:8: axis.old_speed: replaced by speed_dps"));
  EXPECT_THAT(text, HasSubstr("t.toml:9: axis.colour: unknown key"));
  EXPECT_THAT(text, HasSubstr("t.toml:1: axis.required_m: required key is missing"));
  EXPECT_THAT(text, testing::Not(HasSubstr("old_speed: unknown key")));
  EXPECT_EQ(result.issues.size(), 9u) << text;
  const Settings defaults;
  EXPECT_EQ(result.settings.speed_dps, defaults.speed_dps);
  EXPECT_EQ(result.settings.count, defaults.count);
  EXPECT_EQ(result.settings.file, defaults.file);
  EXPECT_EQ(result.settings.offsets_m, defaults.offsets_m);
}

TEST(ReadKeys, TheSameRangesCheckAStructBuiltInCode) {
  EXPECT_TRUE(check_keys(settings_keys(), Settings{}).empty());
  Settings settings;
  settings.speed_dps = -1.0;
  settings.count = 11;
  settings.offsets_m = {0.0, 2.0};
  const std::vector<KeyProblem> problems = check_keys(settings_keys(), settings);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0].to_string(), "speed_dps: must be greater than 0 and at most 360 (got -1)");
  EXPECT_EQ(problems[1].to_string(), "count: must be at least 1 and at most 10 (got 11)");
  EXPECT_EQ(problems[2].to_string(),
            "offsets_m: element 2 must be at least -1 and at most 1 (got 2)");
}

TEST(ReadKeys, TheDefaultsAreDescribedFromADefaultStruct) {
  const std::vector<KeyInfo> keys = describe_keys(settings_keys(), Settings{});
  ASSERT_EQ(keys.size(), settings_keys().size());
  EXPECT_EQ(keys[0].default_text, "30");
  EXPECT_EQ(keys[0].range_text(), "(0, 360]");
  EXPECT_EQ(keys[1].range_text(), "1 to 10");
  EXPECT_EQ(keys[3].default_text, "\"slow\"");
  EXPECT_EQ(keys[3].type_text(), "\"slow\", \"fast\"");
  EXPECT_EQ(keys[6].default_text, "[0, 0]");
  EXPECT_TRUE(keys[8].required);
  EXPECT_EQ(keys[8].default_text, "");  // required: no default
  Settings other;
  other.speed_dps = 12.5;
  EXPECT_EQ(describe_keys(settings_keys(), other)[0].default_text, "12.5");
}

TEST(ReadKeys, ARuleIsReportedAtItsKeysLineButNotOverAProblemThere) {
  TomlDocument document = TomlDocument::parse("[a]\n[a.b]\nx = 1\ny = \"text\"\n", "t.toml");
  TableReader root = document.root();
  if (auto a = root.optional_table("a")) {
    if (auto b = a->optional_table("b")) {
      (void)b->optional_number("x", NumberRange::between(0.0, 1.0));
      (void)b->optional_number("y", NumberRange::between(0.0, 1.0));  // wrong type: reported
      b->reject_unknown_keys();
    }
    report_problems(*a, {{"b.x", "must be below y"}, {"b.y", "echo"}, {"b.x", "and a second"}});
  }
  std::vector<std::string> lines;
  for (const ConfigIssue& issue : document.issues()) lines.push_back(issue.to_string());
  // Both problems at x, none echoing the one at y.
  EXPECT_THAT(lines, testing::ElementsAre("t.toml:4: a.b.y: must be a number, not a string",
                                          "t.toml:3: a.b.x: must be below y",
                                          "t.toml:3: a.b.x: and a second"));
}

// toml++ stays inside the reader: no public header includes it.
TEST(ReadKeys, NoPublicHeaderIncludesTomlPlusPlus) {
  const std::filesystem::path include = std::filesystem::path(FIRETRACK_SOURCE_DIR) / "include";
  const std::regex toml_include(R"(#include\s*[<"]toml\+\+)");
  std::size_t headers = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(include)) {
    if (entry.path().extension() != ".hpp") continue;
    ++headers;
    std::ifstream file(entry.path());
    const std::string text((std::istreambuf_iterator<char>(file)),
                           std::istreambuf_iterator<char>());
    EXPECT_FALSE(std::regex_search(text, toml_include)) << entry.path();
  }
  EXPECT_GT(headers, 50u);
}

}  // namespace
}  // namespace firetrack::config
