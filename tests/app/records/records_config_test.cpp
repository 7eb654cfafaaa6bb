// The [records] table: defaults, every key, and each bad value reported
// with file, line and key.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "firetrack/app/records/records_section.hpp"
#include "firetrack/config/config_error.hpp"
#include "firetrack/config/toml_reader.hpp"

namespace firetrack::app::records {
namespace {

using config::ConfigError;
using config::TableReader;
using config::TomlDocument;
using ::testing::HasSubstr;

RecordsConfig read(const std::string& text) {
  TomlDocument document = TomlDocument::parse(text, "test.toml");
  return config::read_document(document, [](TableReader& root) {
    RecordsConfig records;
    if (auto table = root.optional_table("records")) {
      records = read_records_section(*table, "/etc/firetrack");
    }
    return records;
  });
}

std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const ConfigError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

TEST(RecordsConfig, AnEmptyTableGivesTheDocumentedDefaults) {
  const RecordsConfig records = read("[records]\n");
  EXPECT_EQ(records.directory, "/var/lib/firetrack/incidents");
  EXPECT_EQ(records.max_incidents, 100);
  EXPECT_DOUBLE_EQ(records.max_total_mb, 2000.0);
  EXPECT_DOUBLE_EQ(records.snapshot_period_s, 5.0);
  EXPECT_EQ(records.snapshot_format, SnapshotFormat::jpeg);
  EXPECT_EQ(records.jpeg_quality, 90);
  EXPECT_EQ(records.group_commit_ms, 50);
}

TEST(RecordsConfig, EveryKeyIsRead) {
  const RecordsConfig records = read(R"([records]
directory = "/data/incidents"
max_incidents = 7
max_total_mb = 512.5
snapshot_period_s = 2
snapshot_format = "png"
jpeg_quality = 75
group_commit_ms = 100
)");
  EXPECT_EQ(records.directory, "/data/incidents");
  EXPECT_EQ(records.max_incidents, 7);
  EXPECT_DOUBLE_EQ(records.max_total_mb, 512.5);
  EXPECT_DOUBLE_EQ(records.snapshot_period_s, 2.0);
  EXPECT_EQ(records.snapshot_format, SnapshotFormat::png);
  EXPECT_EQ(records.jpeg_quality, 75);
  EXPECT_EQ(records.group_commit_ms, 100);
}

TEST(RecordsConfig, ARelativeDirectoryIsTakenFromTheConfigFilesFolder) {
  EXPECT_EQ(read("[records]\ndirectory = \"incidents\"\n").directory, "/etc/firetrack/incidents");
}

TEST(RecordsConfig, AGroupCommitAbove100MsIsRefused) {
  EXPECT_THAT(error_of("[records]\ngroup_commit_ms = 150\n"),
              HasSubstr("test.toml:2: records.group_commit_ms"));
  EXPECT_THAT(error_of("[records]\ngroup_commit_ms = 0\n"),
              HasSubstr("test.toml:2: records.group_commit_ms"));
}

TEST(RecordsConfig, EveryBadValueIsReportedAtOnce) {
  const std::string message = error_of(R"([records]
directory = ""
max_incidents = 0
max_total_mb = -1
snapshot_period_s = 0
snapshot_format = "gif"
jpeg_quality = 101
colour = "red"
)");
  EXPECT_THAT(message, HasSubstr("test.toml:2: records.directory: must not be empty"));
  EXPECT_THAT(message, HasSubstr("test.toml:3: records.max_incidents"));
  EXPECT_THAT(message, HasSubstr("test.toml:4: records.max_total_mb"));
  EXPECT_THAT(message, HasSubstr("test.toml:5: records.snapshot_period_s"));
  EXPECT_THAT(message, HasSubstr("test.toml:6: records.snapshot_format"));
  EXPECT_THAT(message, HasSubstr("test.toml:7: records.jpeg_quality"));
  EXPECT_THAT(message, HasSubstr("test.toml:8: records.colour: unknown key"));
}

TEST(RecordsConfig, AWrongTypeIsReported) {
  EXPECT_THAT(error_of("[records]\nmax_incidents = \"many\"\n"),
              HasSubstr("test.toml:2: records.max_incidents"));
  EXPECT_THAT(error_of("[records]\ndirectory = 3\n"), HasSubstr("test.toml:2: records.directory"));
}

}  // namespace
}  // namespace firetrack::app::records
