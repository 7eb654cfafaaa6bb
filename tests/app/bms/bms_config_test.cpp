// Reading [bms]: the defaults, every key, and bad values reported with
// their key and line.

#include <gtest/gtest.h>

#include <string>

#include "firetrack/app/bms/bms_section.hpp"

namespace firetrack::app::bms {
namespace {

using config::ConfigIssue;
using config::TomlDocument;

struct Read {
  BmsServerConfig bms;
  std::vector<ConfigIssue> issues;
};

Read read(const std::string& text) {
  TomlDocument document = TomlDocument::parse(text, "test.toml");
  EXPECT_TRUE(document.parsed());
  auto table = document.root().required_table("bms");
  Read result;
  if (table) result.bms = read_bms_section(*table);
  result.issues = document.issues();
  return result;
}

std::string all(const std::vector<ConfigIssue>& issues) {
  std::string text;
  for (const ConfigIssue& issue : issues) text += issue.to_string() + "\n";
  return text;
}

// The issue at `key`, which must be the only one there.
ConfigIssue issue_at(const std::vector<ConfigIssue>& issues, const std::string& key) {
  ConfigIssue found;
  int count = 0;
  for (const ConfigIssue& issue : issues) {
    if (issue.key != key) continue;
    found = issue;
    ++count;
  }
  EXPECT_EQ(count, 1) << "issues at " << key << " in:\n" << all(issues);
  return found;
}

TEST(BmsConfig, EmptyTableGivesTheDefaults) {
  const Read result = read("[bms]\n");
  EXPECT_TRUE(result.issues.empty()) << all(result.issues);
  EXPECT_FALSE(result.bms.enabled);
  EXPECT_EQ(result.bms.address, "127.0.0.1");
  EXPECT_EQ(result.bms.port, 502);
  EXPECT_EQ(result.bms.max_clients, 8);
  EXPECT_DOUBLE_EQ(result.bms.idle_timeout_s, 60.0);
  EXPECT_DOUBLE_EQ(result.bms.frame_timeout_s, 2.0);
  EXPECT_FALSE(result.bms.commands_enabled);
  EXPECT_TRUE(result.bms.allowed_clients.empty());
}

TEST(BmsConfig, ReadsEveryKey) {
  const Read result = read(R"([bms]
enabled = true
address = "0.0.0.0"
port = 1502
max_clients = 3
idle_timeout_s = 15
frame_timeout_s = 0.5
commands_enabled = true
allowed_clients = ["10.0.0.7", "192.168.10.0/24", "172.16.0.1/32"]
)");
  EXPECT_TRUE(result.issues.empty()) << all(result.issues);
  EXPECT_TRUE(result.bms.enabled);
  EXPECT_EQ(result.bms.address, "0.0.0.0");
  EXPECT_EQ(result.bms.port, 1502);
  EXPECT_EQ(result.bms.max_clients, 3);
  EXPECT_DOUBLE_EQ(result.bms.idle_timeout_s, 15.0);
  EXPECT_DOUBLE_EQ(result.bms.frame_timeout_s, 0.5);
  EXPECT_TRUE(result.bms.commands_enabled);
  EXPECT_EQ(result.bms.allowed_clients,
            (std::vector<std::string>{"10.0.0.7", "192.168.10.0/24", "172.16.0.1/32"}));
}

TEST(BmsConfig, BadValuesNameTheirKeyAndLine) {
  const Read result = read(R"([bms]
enabled = "yes"
address = "localhost"
port = 70000
max_clients = 0
idle_timeout_s = -1
frame_timeout_s = 0
commands_enabled = 1
)");
  EXPECT_EQ(result.issues.size(), 7U) << all(result.issues);
  EXPECT_EQ(issue_at(result.issues, "bms.enabled").line, 2);
  const ConfigIssue address = issue_at(result.issues, "bms.address");
  EXPECT_EQ(address.line, 3);
  EXPECT_NE(address.message.find("IPv4"), std::string::npos) << address.message;
  EXPECT_EQ(issue_at(result.issues, "bms.port").line, 4);
  EXPECT_EQ(issue_at(result.issues, "bms.max_clients").line, 5);
  EXPECT_EQ(issue_at(result.issues, "bms.idle_timeout_s").line, 6);
  EXPECT_EQ(issue_at(result.issues, "bms.frame_timeout_s").line, 7);
  EXPECT_EQ(issue_at(result.issues, "bms.commands_enabled").line, 8);
  EXPECT_EQ(address.file, "test.toml");
}

TEST(BmsConfig, PortZeroIsForTestsOnly) {
  const Read result = read("[bms]\nport = 0\n");
  EXPECT_EQ(issue_at(result.issues, "bms.port").line, 2);
}

TEST(BmsConfig, BadAllowedClientsAreEachNamed) {
  const Read result = read(
      "[bms]\nallowed_clients = [\"10.0.0.300\", \"10.0.0.0/33\", \"10.1\", \"10.0.0.1/x\", "
      "\"10.0.0.2\"]\n");
  EXPECT_EQ(result.issues.size(), 4U) << all(result.issues);
  for (const ConfigIssue& issue : result.issues) {
    EXPECT_EQ(issue.key, "bms.allowed_clients");
    EXPECT_EQ(issue.line, 2);
  }
  EXPECT_NE(all(result.issues).find("\"10.0.0.300\""), std::string::npos);
  EXPECT_NE(all(result.issues).find("\"10.0.0.0/33\""), std::string::npos);
  EXPECT_EQ(result.bms.allowed_clients, std::vector<std::string>{"10.0.0.2"});
}

TEST(BmsConfig, EmptyEntriesAndWrongTypesAreReported) {
  EXPECT_EQ(read("[bms]\nallowed_clients = [\"10.0.0.1\", \"\"]\n").issues.size(), 1U);
  const Read text = read("[bms]\nallowed_clients = \"10.0.0.1\"\n");
  EXPECT_NE(issue_at(text.issues, "bms.allowed_clients").message.find("array of strings"),
            std::string::npos);
  const Read number = read("[bms]\nallowed_clients = [\"10.0.0.1\", 7]\n");
  EXPECT_NE(
      issue_at(number.issues, "bms.allowed_clients").message.find("element 2 must be a string"),
      std::string::npos);
  EXPECT_TRUE(read("[bms]\nallowed_clients = []\n").issues.empty());
}

TEST(BmsConfig, UnknownKeysAreReported) {
  const Read result = read("[bms]\nport = 1502\nunit_id = 1\n");
  EXPECT_EQ(issue_at(result.issues, "bms.unit_id").line, 3);
}

}  // namespace
}  // namespace firetrack::app::bms
