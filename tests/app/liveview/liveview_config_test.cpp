// Reading [liveview]: the defaults, every key, and every mistake reported
// with file, line and key; above all a listening address other than
// loopback without a token.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "firetrack/app/config/config.hpp"
#include "firetrack/app/liveview/liveview_section.hpp"
#include "firetrack/config/config_error.hpp"

namespace firetrack::app::liveview {
namespace {

using config::ConfigIssue;
using config::TomlDocument;
using ::testing::HasSubstr;

struct Read {
  LiveViewConfig live;
  std::vector<ConfigIssue> issues;
};

Read read(const std::string& text) {
  TomlDocument document = TomlDocument::parse(text, "site.toml");
  EXPECT_TRUE(document.parsed());
  auto table = document.root().required_table("liveview");
  Read result;
  if (table) result.live = read_liveview_section(*table);
  result.issues = document.issues();
  return result;
}

std::string all(const std::vector<ConfigIssue>& issues) {
  std::string text;
  for (const ConfigIssue& issue : issues) text += issue.to_string() + "\n";
  return text;
}

const std::string kToken = "0123456789abcdef0123456789abcdef";

TEST(LiveViewConfig, EmptyTableGivesTheDefaults) {
  const Read result = read("[liveview]\n");
  EXPECT_TRUE(result.issues.empty()) << all(result.issues);
  EXPECT_FALSE(result.live.enabled);
  EXPECT_EQ(result.live.address, "127.0.0.1");
  EXPECT_EQ(result.live.port, 8080);
  EXPECT_TRUE(result.live.token.empty());
  EXPECT_EQ(result.live.max_clients, 2);
  EXPECT_DOUBLE_EQ(result.live.stream_fps, 5.0);
  EXPECT_EQ(result.live.jpeg_quality, 70);
}

TEST(LiveViewConfig, ReadsEveryKey) {
  const Read result = read(
      "[liveview]\nenabled = true\naddress = \"0.0.0.0\"\nport = 9000\n"
      "token = \"" +
      kToken + "\"\nmax_clients = 4\nstream_fps = 2.5\njpeg_quality = 55\n");
  EXPECT_TRUE(result.issues.empty()) << all(result.issues);
  EXPECT_TRUE(result.live.enabled);
  EXPECT_EQ(result.live.address, "0.0.0.0");
  EXPECT_EQ(result.live.port, 9000);
  EXPECT_EQ(result.live.token, kToken);
  EXPECT_EQ(result.live.max_clients, 4);
  EXPECT_DOUBLE_EQ(result.live.stream_fps, 2.5);
  EXPECT_EQ(result.live.jpeg_quality, 55);
}

TEST(LiveViewConfig, ANonLoopbackAddressWithoutATokenNamesFileLineAndKey) {
  const Read result = read("# the live view\n[liveview]\nenabled = true\naddress = \"0.0.0.0\"\n");
  ASSERT_EQ(result.issues.size(), 1u) << all(result.issues);
  EXPECT_EQ(result.issues[0].key, "liveview.token");
  EXPECT_EQ(result.issues[0].line, 2);  // the table's line: the key is absent
  EXPECT_THAT(result.issues[0].to_string(), HasSubstr("site.toml:2: liveview.token: is required"));
  EXPECT_THAT(result.issues[0].message, HasSubstr("0.0.0.0"));
}

TEST(LiveViewConfig, AnEmptyTokenIsMissingToo) {
  const Read result = read("[liveview]\naddress = \"10.20.0.7\"\ntoken = \"\"\n");
  ASSERT_EQ(result.issues.size(), 1u) << all(result.issues);
  EXPECT_EQ(result.issues[0].to_string().rfind("site.toml:3: liveview.token: is required", 0), 0u)
      << all(result.issues);
}

TEST(LiveViewConfig, LoopbackNeedsNoToken) {
  for (const char* address : {"127.0.0.1", "127.1.2.3", "::1"}) {
    const Read result = read(std::string("[liveview]\naddress = \"") + address + "\"\n");
    EXPECT_TRUE(result.issues.empty()) << address << ":\n" << all(result.issues);
  }
}

TEST(LiveViewConfig, AShortOrUnsafeTokenIsRefused) {
  for (const char* token : {"short", "has spaces in it 123456", "quote\\\"0123456789abcdef"}) {
    const Read result = read(std::string("[liveview]\ntoken = \"") + token + "\"\n");
    ASSERT_EQ(result.issues.size(), 1u) << token << ":\n" << all(result.issues);
    EXPECT_EQ(result.issues[0].key, "liveview.token");
    EXPECT_EQ(result.issues[0].line, 2);
  }
}

TEST(LiveViewConfig, BadPortNamesLineAndKey) {
  for (const char* port : {"0", "65536", "-1", "\"8080\""}) {
    const Read result = read(std::string("[liveview]\nenabled = true\nport = ") + port + "\n");
    ASSERT_EQ(result.issues.size(), 1u) << port << ":\n" << all(result.issues);
    EXPECT_EQ(result.issues[0].key, "liveview.port") << port;
    EXPECT_EQ(result.issues[0].line, 3) << port;
    EXPECT_EQ(result.live.port, 8080) << "the default stands in for a bad value";
  }
}

TEST(LiveViewConfig, BadValuesAreEachReported) {
  const Read result = read(
      "[liveview]\naddress = \"robot.local\"\nmax_clients = 0\nstream_fps = 0\n"
      "jpeg_quality = 101\ncolour = 1\n");
  for (const char* key : {"liveview.address", "liveview.max_clients", "liveview.stream_fps",
                          "liveview.jpeg_quality", "liveview.colour"}) {
    bool found = false;
    for (const ConfigIssue& issue : result.issues) found |= issue.key == key;
    EXPECT_TRUE(found) << key << " in:\n" << all(result.issues);
  }
}

TEST(LiveViewConfig, LoopbackAddresses) {
  EXPECT_TRUE(is_loopback_address("127.0.0.1"));
  EXPECT_TRUE(is_loopback_address("127.255.0.1"));
  EXPECT_TRUE(is_loopback_address("::1"));
  EXPECT_TRUE(is_loopback_address("::ffff:127.0.0.1"));
  EXPECT_FALSE(is_loopback_address("0.0.0.0"));
  EXPECT_FALSE(is_loopback_address("::"));
  EXPECT_FALSE(is_loopback_address("10.0.0.1"));
  EXPECT_FALSE(is_loopback_address("128.0.0.1"));
  EXPECT_FALSE(is_loopback_address("localhost"));
}

// The section as part of a whole configuration file.
TEST(LiveViewConfig, TheExampleFilesConfigureIt) {
  const std::filesystem::path source(FIRETRACK_SOURCE_DIR);
  const FiretrackConfig robot = load_config(source / "config" / "firetrack.toml");
  EXPECT_FALSE(robot.liveview.enabled);
  EXPECT_EQ(robot.liveview.address, "127.0.0.1");
  const FiretrackConfig sim = load_config(source / "config" / "sim.toml");
  EXPECT_TRUE(sim.liveview.enabled);
  EXPECT_EQ(sim.liveview.address, "127.0.0.1");
  EXPECT_EQ(sim.liveview.port, 8081);
}

}  // namespace
}  // namespace firetrack::app::liveview
