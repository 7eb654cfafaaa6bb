// tools/demo.sh's last step as a first run on a fresh clone shows it:
// firetrackd through tools/demo-daemon.sh, as the demo runs it, on
// config/sim.toml with nothing made beside config/ yet (no records/).

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "sim_daemon_config.hpp"

namespace firetrack::testing_support {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const fs::path kSource(FIRETRACK_SOURCE_DIR);

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void replace_once(std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << "config/sim.toml no longer has: " << from;
  text.replace(at, from.size(), to);
}

// The clone's config/ and scenarios/ as the repository has them, save the
// ports of the BMS server and the live view: tests run side by side, and a
// person may be running the demo itself.
void lay_out_a_fresh_clone(const fs::path& clone) {
  fs::create_directories(clone / "config");
  fs::create_directories(clone / "scenarios");
  std::string config = read_text(kSource / "config" / "sim.toml");
  replace_once(config, "port = 1502", text_of("port = ", free_port()));
  replace_once(config, "port = 8081", text_of("port = ", free_port()));
  std::ofstream(clone / "config" / "sim.toml") << config;
  fs::copy_file(kSource / "scenarios" / "paper_45_45.toml",
                clone / "scenarios" / "paper_45_45.toml");
}

TEST(Demo, TheDaemonsFirstRunLogsNoWarningAndKeepsItsAimMapInTheDemosFolder) {
  // Its own folder: this test may run in two builds at once.
  const fs::path clone = fresh_folder(text_of("firetrack-demo-clone-", getpid()));
  lay_out_a_fresh_clone(clone);
  const fs::path output = clone / "build" / "release" / "demo-incidents";
  ChildProcess demo({"/bin/bash", (kSource / "tools" / "demo-daemon.sh").string(),
                     text_of(FIRETRACK_BINARY_DIR, "/bin"),
                     (clone / "config" / "sim.toml").string(), output.string()});
  // The incident is 120 simulated seconds at four times real time.
  const std::optional<int> status = demo.wait_for_exit(120s);
  ASSERT_TRUE(status) << "still running after 120 s\n" << demo.standard_error();
  EXPECT_EQ(*status, 0) << demo.standard_error();

  // journald's form: <0> to <4> are emergency to warning.
  int lines = 0;
  for (const TimedLine& line : demo.timed_lines()) {
    ++lines;
    const bool warning_or_worse = line.text.size() >= 3 && line.text[0] == '<' &&
                                  line.text[1] >= '0' && line.text[1] <= '4' && line.text[2] == '>';
    EXPECT_FALSE(warning_or_worse) << line.text;
  }
  EXPECT_GT(lines, 10) << demo.standard_error();

  const fs::path aim_map = output / "aim_map.json";
  ASSERT_TRUE(fs::exists(aim_map)) << demo.standard_error();
  const nlohmann::json map = nlohmann::json::parse(read_text(aim_map));
  EXPECT_EQ(map.at("format"), "firetrack-aim-map");
  EXPECT_FALSE(map.at("bins").empty()) << "the incident's settled shots taught no bin";

  std::vector<fs::path> incidents;
  for (const fs::directory_entry& entry : fs::directory_iterator(output)) {
    if (fs::exists(entry.path() / "summary.json")) incidents.push_back(entry.path());
  }
  ASSERT_EQ(incidents.size(), 1u) << demo.standard_error();
  const nlohmann::json summary = nlohmann::json::parse(read_text(incidents[0] / "summary.json"));
  EXPECT_EQ(summary.at("outcome"), "extinguished");

  // Nothing beside the configuration: config/sim.toml's own ../records.
  EXPECT_FALSE(fs::exists(clone / "records"));
  fs::remove_all(clone);
}

}  // namespace
}  // namespace firetrack::testing_support
