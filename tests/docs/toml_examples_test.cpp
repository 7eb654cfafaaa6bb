// Every ```toml example of README.md and docs/*.md, read as its mark says
// (docs/doc-examples.md): a whole configuration or a fragment pasted over
// config/sim.toml goes through `firetrackd --check-config` from a config/
// folder of its own, so that relative paths resolve as beside sim.toml; a
// scenario (whole or pasted over a base scenario) through the scenario
// reader; a shots file through fit-compensation's reader; an outline's
// tables must be tables a checked example or a shipped configuration has.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "firetrack/app/calibration/shots_fit.hpp"
#include "firetrack/config/config_error.hpp"
#include "firetrack/sim/scenario.hpp"
#include "markdown_examples.hpp"
#include "paste_fragment.hpp"
#include "run_process.hpp"

namespace firetrack::docs_testing {
namespace {

namespace fs = std::filesystem;
using testing_support::paste_table;

const fs::path kSource(FIRETRACK_SOURCE_DIR);
// What scenario fragments are pasted over (docs/doc-examples.md).
const fs::path kBaseScenario = fs::path("scenarios") / "paper_35_35.toml";

std::string file_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string toml_text(const toml::table& table) {
  std::ostringstream text;
  text << table;
  return text.str() + '\n';
}

// A mark as docs/doc-examples.md defines it.
struct TomlMark {
  enum class Kind { configuration, fragment, scenario, scenario_fragment, shots_file, outline };
  Kind kind = Kind::configuration;
  std::string table;           // fragment in [table]: its keys belong to that table
  bool over_previous = false;  // fragment over the example above, not sim.toml
  bool over_hardware = false;  // fragment over config/firetrack.toml, not sim.toml
  std::string replacing;       // a table of the base removed first, the fragment its whole
};

std::optional<TomlMark> parse_mark(const std::string& mark) {
  TomlMark parsed;
  if (mark.empty()) return parsed;
  const auto only = [](TomlMark::Kind kind) {
    TomlMark plain;
    plain.kind = kind;
    return plain;
  };
  if (mark == "scenario") return only(TomlMark::Kind::scenario);
  if (mark == "scenario fragment") return only(TomlMark::Kind::scenario_fragment);
  if (mark == "shots file") return only(TomlMark::Kind::shots_file);
  if (mark == "outline") return only(TomlMark::Kind::outline);
  static const std::regex fragment(
      R"(fragment( in \[([A-Za-z0-9_.]+)\])?( over (the example above|config/firetrack\.toml))?)"
      R"((, replacing \[([A-Za-z0-9_.]+)\])?)");
  std::smatch match;
  if (!std::regex_match(mark, match, fragment)) return std::nullopt;
  parsed.kind = TomlMark::Kind::fragment;
  parsed.table = match[2].str();
  parsed.over_previous = match[4].str() == "the example above";
  parsed.over_hardware = match[4].str() == "config/firetrack.toml";
  parsed.replacing = match[6].str();
  return parsed;
}

// `fragment`'s keys put into the table `dotted` ("devices.modbus.azimuth").
toml::table nested_in(const std::string& dotted, toml::table fragment) {
  if (dotted.empty()) return fragment;
  std::vector<std::string> parts;
  std::stringstream names(dotted);
  for (std::string part; std::getline(names, part, '.');) parts.push_back(part);
  toml::table table = std::move(fragment);
  for (auto part = parts.rbegin(); part != parts.rend(); ++part) {
    toml::table outer;
    outer.insert(*part, std::move(table));
    table = std::move(outer);
  }
  return table;
}

// The table `dotted` and everything in it, gone from `root`.
void remove_table(toml::table& root, const std::string& dotted) {
  const auto dot = dotted.rfind('.');
  toml::table* parent =
      dot == std::string::npos ? &root : root.at_path(dotted.substr(0, dot)).as_table();
  if (parent) parent->erase(dot == std::string::npos ? dotted : dotted.substr(dot + 1));
}

void collect_tables(const toml::table& table, const std::string& prefix,
                    std::set<std::string>& paths) {
  for (const auto& [key, value] : table) {
    std::string path = prefix.empty() ? std::string() : prefix + ".";
    path += key.str();
    if (const toml::table* inner = value.as_table()) {
      paths.insert(path);
      collect_tables(*inner, path, paths);
    } else if (const toml::array* array = value.as_array(); array && array->is_array_of_tables()) {
      paths.insert(path);
      for (const auto& element : *array) collect_tables(*element.as_table(), path, paths);
    }
  }
}

class TomlExamples : public ::testing::Test {
 protected:
  // A folder of this test's own (tests run side by side): config/ holds the
  // examples beside links to the shipped configuration files, scenarios/
  // links to the source tree's, records/ is where sim.toml's "../records"
  // lands.
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("firetrack-doc-toml-" + std::to_string(::getpid()));
    fs::remove_all(folder_);
    fs::create_directories(folder_ / "config");
    for (const auto& entry : fs::directory_iterator(kSource / "config")) {
      fs::create_symlink(entry.path(), folder_ / "config" / entry.path().filename());
    }
    fs::create_directory_symlink(kSource / "scenarios", folder_ / "scenarios");
    pages_ = read_every_page(kSource);
  }
  void TearDown() override { fs::remove_all(folder_); }

  // `firetrackd --check-config` on `text` written where sim.toml is; an
  // empty string where it passes without warnings, else why not.
  std::string check_config(const CodeBlock& block, const std::string& text) {
    const std::string name = block.file.stem().string() + "-" + std::to_string(block.line);
    const fs::path path = folder_ / "config" / (name + ".toml");
    std::ofstream(path) << text;
    const testing_support::ProcessResult result =
        testing_support::run_process({testing_support::built_executable("firetrackd"), "--config",
                                      path.string(), "--check-config"});
    if (result.exit_status == 0 &&
        result.standard_output.find("configuration OK") != std::string::npos &&
        result.standard_error.find("warning") == std::string::npos) {
      return {};
    }
    return "firetrackd --check-config exited " + std::to_string(result.exit_status) + ":\n" +
           result.standard_error + result.standard_output + "the file checked:\n" + text;
  }

  fs::path folder_;
  std::vector<MarkdownPage> pages_;
};

TEST_F(TomlExamples, EachPassesTheCheckItsMarkNames) {
  const std::string sim_toml = file_text(kSource / "config" / "sim.toml");
  std::set<std::string> known_tables;
  collect_tables(toml::parse(sim_toml), "", known_tables);
  const std::string hardware_toml = file_text(kSource / "config" / "firetrack.toml");
  collect_tables(toml::parse(hardware_toml), "", known_tables);
  std::vector<std::pair<const CodeBlock*, toml::table>> outlines;
  int configurations = 0;
  int scenarios = 0;
  for (const MarkdownPage& page : pages_) {
    std::optional<toml::table> previous;  // the last configuration checked on this page
    for (const CodeBlock& block : page.blocks) {
      if (block.language != "toml") continue;
      const std::optional<TomlMark> mark = parse_mark(block.mark);
      if (!mark) {
        ADD_FAILURE() << block.where() << ": unknown mark \"" << block.mark
                      << "\" (docs/doc-examples.md lists the marks)";
        continue;
      }
      toml::table example;
      try {
        example = toml::parse(block.text, block.where());
      } catch (const toml::parse_error& error) {
        ADD_FAILURE() << block.where() << ": not TOML: " << error.description() << " (line "
                      << error.source().begin.line << " of the block)";
        continue;
      }
      switch (mark->kind) {
        case TomlMark::Kind::configuration:
        case TomlMark::Kind::fragment: {
          toml::table checked = example;
          if (mark->kind == TomlMark::Kind::fragment) {
            if (mark->over_previous && !previous) {
              ADD_FAILURE() << block.where() << ": \"over the example above\", but no "
                            << "configuration example comes before it on this page";
              continue;
            }
            checked = mark->over_previous   ? *previous
                      : mark->over_hardware ? toml::parse(hardware_toml)
                                            : toml::parse(sim_toml);
            if (!mark->replacing.empty()) remove_table(checked, mark->replacing);
            paste_table(checked, nested_in(mark->table, example));
          }
          ++configurations;
          const std::string problem = check_config(block, toml_text(checked));
          if (!problem.empty())
            ADD_FAILURE() << block.where() << ": the example fails:\n" << problem;
          collect_tables(checked, "", known_tables);
          previous = std::move(checked);
          break;
        }
        case TomlMark::Kind::scenario:
        case TomlMark::Kind::scenario_fragment: {
          toml::table scenario = example;
          if (mark->kind == TomlMark::Kind::scenario_fragment) {
            scenario = toml::parse(file_text(kSource / kBaseScenario));
            paste_table(scenario, example);
          }
          ++scenarios;
          // The reader's lines are the checked text's, printed with it.
          const std::string checked = toml_text(scenario);
          try {
            sim::parse_scenario(checked, "the scenario checked");
          } catch (const config::ConfigError& error) {
            ADD_FAILURE() << block.where() << ": the scenario does not load:\n"
                          << error.what() << "\nthe scenario checked:\n"
                          << checked;
          }
          break;
        }
        case TomlMark::Kind::shots_file: {
          const auto shots = app::calibration::parse_shots(block.text, block.where());
          if (!shots) {
            ADD_FAILURE() << block.where() << ": the shots file does not load:\n" << shots.error();
          } else {
            EXPECT_FALSE(shots->empty()) << block.where() << ": a shots file without shots";
          }
          break;
        }
        case TomlMark::Kind::outline:
          outlines.emplace_back(&block, example);
          break;
      }
    }
  }
  for (const auto& [block, outline] : outlines) {
    std::set<std::string> named;
    collect_tables(outline, "", named);
    for (const std::string& table : named) {
      EXPECT_TRUE(known_tables.count(table))
          << block->where() << ": the outline names [" << table
          << "], which no checked example and no shipped configuration has";
    }
  }
  // The docs have configuration and scenario examples: a reader that
  // found none would pass everything.
  EXPECT_GT(configurations, 0);
  EXPECT_GT(scenarios, 0);
}

// The marks themselves: a misspelt mark must not pass as "unmarked".
TEST(TomlExampleMarks, AreReadAsDocExamplesSays) {
  EXPECT_EQ(parse_mark("")->kind, TomlMark::Kind::configuration);
  const auto in_table = parse_mark("fragment in [devices.modbus.azimuth] over the example above");
  ASSERT_TRUE(in_table);
  EXPECT_EQ(in_table->kind, TomlMark::Kind::fragment);
  EXPECT_EQ(in_table->table, "devices.modbus.azimuth");
  EXPECT_TRUE(in_table->over_previous);
  EXPECT_EQ(parse_mark("scenario fragment")->kind, TomlMark::Kind::scenario_fragment);
  const auto over_hardware = parse_mark("fragment over config/firetrack.toml");
  ASSERT_TRUE(over_hardware);
  EXPECT_TRUE(over_hardware->over_hardware);
  EXPECT_FALSE(over_hardware->over_previous);
  EXPECT_FALSE(parse_mark("fragmnet"));
  EXPECT_FALSE(parse_mark("fragment over sim.toml"));
}

TEST(TomlExampleMarks, ReplacingRemovesTheBasesTableFirst) {
  const auto mark = parse_mark("fragment over config/firetrack.toml, replacing [devices.gpio]");
  ASSERT_TRUE(mark);
  EXPECT_TRUE(mark->over_hardware);
  EXPECT_EQ(mark->replacing, "devices.gpio");
  toml::table base =
      toml::parse("[devices]\ncamera = 'v4l2'\n[devices.gpio.estop]\nline_offset = 3\n");
  remove_table(base, mark->replacing);
  paste_table(base, toml::parse("[devices.gpio.valve]\nline_offset = 4\n"));
  EXPECT_FALSE(base.at_path("devices.gpio.estop"));
  EXPECT_EQ(base.at_path("devices.gpio.valve.line_offset").value<int>(), 4);
  EXPECT_EQ(base.at_path("devices.camera").value<std::string>(), "v4l2");
}

TEST(TomlExampleMarks, AFragmentInATableNestsItsKeys) {
  const toml::table nested = nested_in("devices.modbus.azimuth", toml::parse("unit_id = 1"));
  EXPECT_EQ(nested.at_path("devices.modbus.azimuth.unit_id").value<int>(), 1);
}

}  // namespace
}  // namespace firetrack::docs_testing
