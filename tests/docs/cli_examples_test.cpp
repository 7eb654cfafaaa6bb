// The command lines the docs show for the project's programs
// (docs/doc-examples.md): every one in a ```sh or ```console block is run
// with the build's bin/ from a folder of the test's own, as from a checkout
// (its scenarios/ and build/release/bin/ are links, config/ holds links to
// the shipped files), with a time
// limit; every option any mention shows (synopses, inline code, examples
// marked "arguments only") is one the program's --help lists.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "markdown_examples.hpp"
#include "run_process.hpp"

namespace firetrack::docs_testing {
namespace {

namespace fs = std::filesystem;

const fs::path kSource(FIRETRACK_SOURCE_DIR);
const std::set<std::string> kPrograms{"firetrackd",       "firetrack-sim",
                                      "firetrack-detect", "firetrack-calibrate",
                                      "firetrack-bench",  "firetrack-campaign"};
// Programs whose first word after the name may be a subcommand.
const std::set<std::string> kWithSubcommands{"firetrack-calibrate", "firetrack-detect"};
// The longest a documented example may run, seconds.
constexpr int kTimeLimitS = 90;

// Where a documented path of an installed robot is, in the source tree:
// the file `cmake --install` puts there (CMakeLists.txt).
const std::vector<std::pair<std::string, std::string>> kInstalledPaths{
    {"/etc/firetrack/firetrack.toml", "config/firetrack.toml"}};

std::vector<std::string> words_of(const std::string& text) {
  std::vector<std::string> words;
  std::stringstream stream(text);
  for (std::string word; stream >> word;) words.push_back(word);
  return words;
}

// One of the programs, named bare or by a path ending in bin/NAME.
std::string program_named(const std::string& word) {
  const std::string name = fs::path(word).filename().string();
  if (!kPrograms.count(name)) return {};
  if (word != name && word.find("bin/" + name) == std::string::npos) return {};
  return name;
}

// A command line shown in the docs.
struct Mention {
  std::string where;
  std::string text;     // the whole command, continuation lines joined
  std::string program;  // "firetrack-calibrate"
  std::string subcommand;
  bool runnable = false;  // from a ```sh or ```console block
  std::string mark;       // the block's mark
};

// The program the command line starts with (after sudo and VAR=value),
// with its subcommand; empty where it is none of the programs.
bool read_program(Mention& mention) {
  const std::vector<std::string> words = words_of(mention.text);
  std::size_t at = 0;
  while (at < words.size() && (words[at] == "sudo" ||
                               (words[at].find('=') != std::string::npos && words[at][0] != '-'))) {
    ++at;
  }
  if (at >= words.size()) return false;
  mention.program = program_named(words[at]);
  if (mention.program.empty()) return false;
  if (kWithSubcommands.count(mention.program) && at + 1 < words.size() &&
      std::regex_match(words[at + 1], std::regex("[a-z][a-z0-9-]*"))) {
    mention.subcommand = words[at + 1];
  }
  return true;
}

// A test program of this build run by its path ("build/release/bin/NAME
// --gtest_filter=..."), from the program on and up to a pipe; empty where
// the line runs none.
std::string test_program_command(const std::string& text) {
  const std::vector<std::string> words = words_of(text);
  std::size_t at = 0;
  while (at < words.size() && (words[at] == "sudo" ||
                               (words[at].find('=') != std::string::npos && words[at][0] != '-'))) {
    ++at;
  }
  const std::string prefix = "build/release/bin/";
  if (at >= words.size() || words[at].rfind(prefix, 0) != 0 ||
      kPrograms.count(words[at].substr(prefix.size()))) {
    return {};
  }
  std::string command;
  for (; at < words.size() && words[at] != "|" && words[at][0] != '#'; ++at) {
    if (!command.empty()) command += ' ';
    command += words[at];
  }
  return command;
}

// The command without its trailing "# comment" (a '#' that starts a word,
// outside quotes), so that options can be added after it.
std::string without_comment(const std::string& command) {
  char quote = 0;
  for (std::size_t i = 0; i < command.size(); ++i) {
    const char c = command[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '#' && (i == 0 || command[i - 1] == ' ' || command[i - 1] == '\t')) {
      return trimmed(command.substr(0, i));
    }
  }
  return command;
}

struct LogicalLine {
  int line = 0;
  std::string text;
};

// A block's commands, continuation lines joined: after a backslash in a
// shell block, or indented under a synopsis elsewhere; in a console block
// only the lines after "$ ".
std::vector<LogicalLine> logical_lines(const CodeBlock& block, bool shell) {
  std::vector<LogicalLine> lines;
  std::stringstream text(block.text);
  int line = block.line;
  bool continues = false;  // the last line ended in a backslash
  for (std::string row; std::getline(text, row);) {
    ++line;
    if (block.language == "console" && !continues) {
      if (row.rfind("$ ", 0) != 0) continue;
      row = row.substr(2);
    }
    const bool indented = !row.empty() && (row[0] == ' ' || row[0] == '\t');
    if (!lines.empty() && (continues || (!shell && indented))) {
      // Appended in two steps: GCC 12 at -O3 warns falsely (-Wrestrict) on " " + text.
      lines.back().text += ' ';
      lines.back().text += trimmed(row);
    } else {
      lines.push_back({line, trimmed(row)});
    }
    continues = !lines.back().text.empty() && lines.back().text.back() == '\\';
    if (continues) lines.back().text.pop_back();
  }
  return lines;
}

// The parts of a shell line that a ctest example lists: each command of
// "a && b; c" whose program is ctest.
std::vector<std::string> ctest_parts(const std::string& text) {
  std::vector<std::string> parts;
  const std::regex separator(R"(\s*(&&|\|\||;)\s*)");
  for (std::sregex_token_iterator part(text.begin(), text.end(), separator, -1), end; part != end;
       ++part) {
    const std::vector<std::string> words = words_of(part->str());
    const std::size_t at = !words.empty() && words[0] == "sudo" ? 1 : 0;
    if (at < words.size() && words[at] == "ctest") parts.push_back(trimmed(part->str()));
  }
  return parts;
}

std::vector<Mention> mentions_in(const std::vector<MarkdownPage>& pages) {
  std::vector<Mention> mentions;
  const std::set<std::string> not_commands{"toml", "json", "cpp", "python"};
  for (const MarkdownPage& page : pages) {
    for (const CodeBlock& block : page.blocks) {
      if (not_commands.count(block.language)) continue;
      const bool shell = block.language == "sh" || block.language == "console";
      for (const LogicalLine& line : logical_lines(block, shell)) {
        if (line.text.empty() || line.text[0] == '#') continue;
        Mention mention;
        mention.where = block.file.string() + ":" + std::to_string(line.line);
        mention.text = line.text;
        mention.runnable = shell;
        mention.mark = block.mark;
        if (read_program(mention)) mentions.push_back(mention);
        if (!shell) continue;
        if (const std::string test = test_program_command(line.text); !test.empty()) {
          Mention listing = mention;
          listing.text = test;
          listing.program = "test program";
          mentions.push_back(listing);
        }
        for (const std::string& part : ctest_parts(without_comment(line.text))) {
          Mention listing = mention;
          listing.text = part;
          listing.program = "ctest";
          mentions.push_back(listing);
        }
      }
    }
    for (const InlineCode& code : page.inline_code) {
      Mention mention;
      mention.where = code.file.string() + ":" + std::to_string(code.line);
      mention.text = code.text;
      if (read_program(mention)) mentions.push_back(mention);
      // A ctest command on this build (the release preset's folder) is
      // listed like one in a block; other presets' builds are not this one.
      const bool this_build = code.text.find("--preset release") != std::string::npos ||
                              code.text.find("--test-dir build/release") != std::string::npos;
      if (!this_build) continue;
      for (const std::string& part : ctest_parts(code.text)) {
        Mention listing = mention;
        listing.text = part;
        listing.program = "ctest";
        listing.runnable = true;
        mentions.push_back(listing);
      }
    }
  }
  return mentions;
}

// The options a command line gives: "--name" of "--name value",
// "--name=value" and "[--name]".
std::vector<std::string> options_of(const std::string& text) {
  std::vector<std::string> options;
  const std::regex option(R"((^|[\s\[|])(--[A-Za-z][A-Za-z0-9_-]*))");
  for (std::sregex_iterator match(text.begin(), text.end(), option), end; match != end; ++match) {
    options.push_back((*match)[2].str());
  }
  return options;
}

bool lists_option(const std::string& help, const std::string& name) {
  const std::regex listed("(^|[^A-Za-z0-9_-])" + name + "([^A-Za-z0-9_-]|$)");
  return std::regex_search(help, listed);
}

// A documented command with a cheaper mark's options in place of its own:
// "cheaper --trials 2" gives --trials 2 wherever --trials was, or adds it.
std::string made_cheaper(std::string command, const std::string& mark) {
  command = without_comment(command);
  const std::vector<std::string> words = words_of(mark.substr(std::string("cheaper").size()));
  for (std::size_t i = 0; i < words.size(); ++i) {
    std::string name = words[i];
    std::string value;
    const auto equals = name.find('=');
    if (equals != std::string::npos) {
      value = name.substr(equals);
      name = name.substr(0, equals);
    } else if (i + 1 < words.size() && words[i + 1].rfind("--", 0) != 0) {
      value = " " + words[++i];
    }
    const std::regex given("(\\s)" + name + "(=[^\\s]*|\\s+[^-\\s][^\\s]*)?");
    if (std::regex_search(command, given)) {
      command = std::regex_replace(command, given, "$1" + name + value,
                                   std::regex_constants::format_first_only);
    } else {
      command += " " + name + value;
    }
  }
  return command;
}

class CliExamples : public ::testing::Test {
 protected:
  void SetUp() override { mentions_ = mentions_in(read_every_page(kSource)); }

  // `program [subcommand] --help`, once each.
  const testing_support::ProcessResult& help(const Mention& mention) {
    const std::string key = mention.program + " " + mention.subcommand;
    auto known = help_.find(key);
    if (known == help_.end()) {
      std::vector<std::string> argv{testing_support::built_executable(mention.program)};
      if (!mention.subcommand.empty()) argv.push_back(mention.subcommand);
      argv.push_back("--help");
      known = help_.emplace(key, testing_support::run_process(argv)).first;
    }
    return known->second;
  }

  std::vector<Mention> mentions_;
  std::map<std::string, testing_support::ProcessResult> help_;
};

TEST_F(CliExamples, EveryOptionShownIsOneTheProgramTakes) {
  int checked = 0;
  for (const Mention& mention : mentions_) {
    if (mention.program == "ctest" || mention.program == "test program") continue;  // below
    if (mention.runnable && mention.mark != "arguments only") continue;             // run below
    const testing_support::ProcessResult& listed = help(mention);
    const std::string text = listed.standard_output + listed.standard_error;
    ASSERT_EQ(listed.exit_status, 0)
        << mention.where << ": " << mention.program << " " << mention.subcommand
        << " --help failed (is \"" << mention.subcommand << "\" a subcommand?):\n"
        << text;
    // An unknown subcommand's --help is the program's own: its usage line
    // names the subcommand only where there is one.
    EXPECT_TRUE(mention.subcommand.empty() || text.find(mention.program + " " + mention.subcommand +
                                                        " [OPTIONS]") != std::string::npos)
        << mention.where << ": `" << mention.text << "`: " << mention.program
        << " has no subcommand " << mention.subcommand;
    for (const std::string& option : options_of(mention.text)) {
      ++checked;
      EXPECT_TRUE(lists_option(text, option))
          << mention.where << ": `" << mention.text << "`: " << mention.program << " "
          << mention.subcommand << " has no option " << option;
    }
  }
  EXPECT_GT(checked, 0);
}

TEST_F(CliExamples, EveryRunnableExampleRunsFromACheckout) {
  const fs::path folder =
      fs::temp_directory_path() / ("firetrack-doc-cli-" + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder / "build");
  // config/ a folder of links, not a link: a path relative to a
  // configuration ("../records") then lands in this folder, not the sources.
  fs::create_directories(folder / "config");
  for (const auto& entry : fs::directory_iterator(kSource / "config")) {
    fs::create_symlink(entry.path(), folder / "config" / entry.path().filename());
  }
  fs::create_directory_symlink(kSource / "scenarios", folder / "scenarios");
  fs::create_symlink(kSource / "CMakePresets.json", folder / "CMakePresets.json");
  // build/release is this build (ctest --preset release lists its tests).
  fs::create_directory_symlink(FIRETRACK_BINARY_DIR, folder / "build" / "release");
  const fs::path bin = fs::path(FIRETRACK_BINARY_DIR) / "bin";
  const char* path = std::getenv("PATH");
  const std::string search_path = "PATH=" + bin.string() + ":" + (path ? path : "/usr/bin:/bin");
  int run = 0;
  for (const Mention& mention : mentions_) {
    if (!mention.runnable || mention.mark == "arguments only") continue;
    if (!mention.mark.empty() && mention.mark.rfind("cheaper ", 0) != 0) {
      ADD_FAILURE() << mention.where << ": unknown mark \"" << mention.mark
                    << "\" (docs/doc-examples.md lists the marks)";
      continue;
    }
    std::string command =
        mention.mark.empty() ? mention.text : made_cheaper(mention.text, mention.mark);
    // The test runs as whoever runs it.
    if (command.rfind("sudo ", 0) == 0) command = trimmed(command.substr(5));
    // A ctest example lists the tests it would run, which must be some.
    const bool listing = mention.program == "ctest";
    if (listing) command = without_comment(command) + " -N";
    // A test program's example lists the cases it would run, some.
    const bool test_program = mention.program == "test program";
    if (test_program) command += " --gtest_list_tests";
    for (const auto& [installed, source] : kInstalledPaths) {
      for (auto at = command.find(installed); at != std::string::npos;
           at = command.find(installed)) {
        command.replace(at, installed.size(), source);
      }
    }
    ++run;
    const testing_support::ProcessResult result = testing_support::run_process(
        {"/usr/bin/env", "-C", folder.string(), search_path, "timeout", "-k", "5",
         std::to_string(kTimeLimitS), "/bin/sh", "-c", command});
    EXPECT_EQ(result.exit_status, 0)
        << mention.where << ": `" << command << "` exited " << result.exit_status
        << (result.exit_status == 124 ? " (the time limit)" : "") << ":\n"
        << result.standard_error << result.standard_output;
    if (test_program) {
      EXPECT_TRUE(std::regex_search(result.standard_output, std::regex("\n  [A-Za-z0-9_/]")))
          << mention.where << ": `" << command << "` lists no test case:\n"
          << result.standard_output;
      continue;
    }
    if (!listing) continue;
    std::smatch total;
    const bool counted =
        std::regex_search(result.standard_output, total, std::regex(R"(Total Tests: (\d+))"));
    EXPECT_TRUE(counted && std::stoi(total[1].str()) > 0)
        << mention.where << ": `" << command << "` selects no test:\n"
        << result.standard_output;
  }
  fs::remove_all(folder);
  EXPECT_GT(run, 0);
}

TEST(CliExampleParts, ACheaperMarkReplacesOrAddsOptions) {
  EXPECT_EQ(made_cheaper("firetrack-campaign --trials 200 --seed 1", "cheaper --trials 2"),
            "firetrack-campaign --trials 2 --seed 1");
  EXPECT_EQ(made_cheaper("firetrack-bench", "cheaper --benchmark_filter=BM_AimSolve"),
            "firetrack-bench --benchmark_filter=BM_AimSolve");
  EXPECT_EQ(made_cheaper("firetrack-bench --benchmark_filter=Jet", "cheaper --benchmark_filter=X"),
            "firetrack-bench --benchmark_filter=X");
}

TEST(CliExampleParts, OptionsGoBeforeTheComment) {
  EXPECT_EQ(made_cheaper("firetrack-bench   # medians over 9", "cheaper --benchmark_min_time=0.01"),
            "firetrack-bench --benchmark_min_time=0.01");
  EXPECT_EQ(without_comment("firetrack-bench --benchmark_filter='a#b' # x"),
            "firetrack-bench --benchmark_filter='a#b'");
}

TEST(CliExampleParts, OptionsAreReadFromSynopsesAndExamples) {
  EXPECT_THAT(options_of("firetrackd [--config FILE] [--test-shots [--test-shots-directory DIR]]"),
              ::testing::ElementsAre("--config", "--test-shots", "--test-shots-directory"));
  EXPECT_THAT(options_of("firetrack-bench --benchmark_filter='Flame|Jet'"),
              ::testing::ElementsAre("--benchmark_filter"));
  EXPECT_TRUE(lists_option("  --trials UINT", "--trials"));
  EXPECT_FALSE(lists_option("  --trials-max UINT", "--trials"));
}

TEST(CliExampleParts, CtestCommandsAreFoundInsideAShellLine) {
  EXPECT_THAT(
      ctest_parts("sudo modprobe gpio-sim && sudo ctest --test-dir build/release -L hardware"),
      ::testing::ElementsAre("sudo ctest --test-dir build/release -L hardware"));
  EXPECT_THAT(ctest_parts("cmake --build --preset release; ctest --preset release"),
              ::testing::ElementsAre("ctest --preset release"));
  EXPECT_TRUE(ctest_parts("ctestify --x").empty());
}

TEST(CliExampleParts, ATestProgramIsRunUpToItsPipe) {
  EXPECT_EQ(test_program_command("build/release/bin/hil_fault_matrix_test --gtest_filter='F.*' | "
                                 "grep '^fault-matrix:'"),
            "build/release/bin/hil_fault_matrix_test --gtest_filter='F.*'");
  EXPECT_EQ(test_program_command("DEVICE=/dev/x build/release/bin/drivers_v4l2_hardware_tests"),
            "build/release/bin/drivers_v4l2_hardware_tests");
  EXPECT_EQ(test_program_command("build/release/bin/firetrack-bench"), "");
  EXPECT_EQ(test_program_command("tools/fuzz.sh all 600"), "");
}

TEST(CliExampleParts, AProgramIsNamedBareOrByItsBuildPath) {
  Mention mention;
  mention.text = "sudo FOO=1 build/release/bin/firetrack-calibrate fit-compensation --shots F";
  ASSERT_TRUE(read_program(mention));
  EXPECT_EQ(mention.program, "firetrack-calibrate");
  EXPECT_EQ(mention.subcommand, "fit-compensation");
  mention.text = "tools/demo.sh";
  EXPECT_FALSE(read_program(mention));
}

}  // namespace
}  // namespace firetrack::docs_testing
