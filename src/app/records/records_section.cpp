#include "firetrack/app/records/records_section.hpp"

#include "firetrack/config/read_keys.hpp"

namespace firetrack::app::records {

const char* name(SnapshotFormat format) { return format == SnapshotFormat::png ? "png" : "jpeg"; }

const config::Tables<RecordsConfig>& records_tables() {
  using config::NumberRange;
  using Records = RecordsConfig;
  static const config::Tables<Records> tables{{
      "",
      "docs/records.md",
      {
          config::path("directory", &Records::directory, "one folder per incident below it"),
          config::integer("max_incidents", &Records::max_incidents, 1, 100000, "",
                          "the oldest incident folders are removed beyond this many"),
          // 10 TB: beyond it the number is a unit slip, not a disk.
          config::number("max_total_mb", &Records::max_total_mb, NumberRange::positive(1e7), "MB",
                         "or beyond this size in all"),
          config::number("snapshot_period_s", &Records::snapshot_period_s,
                         NumberRange::positive(3600.0), "s",
                         "a snapshot this often while spraying"),
          config::choice("snapshot_format", &Records::snapshot_format,
                         {{"jpeg", SnapshotFormat::jpeg}, {"png", SnapshotFormat::png}},
                         "how snapshots are encoded"),
          config::integer("jpeg_quality", &Records::jpeg_quality, 1, 100, "",
                          "JPEG quality of the snapshots"),
          // Above 100 ms a line could sit in memory longer than the records
          // promise.
          config::integer("group_commit_ms", &Records::group_commit_ms, 1, 100, "ms",
                          "a commit (one write, one fsync) at most this long after the last"),
      },
  }};
  return tables;
}

RecordsConfig read_records_section(config::TableReader& table,
                                   const std::filesystem::path& config_folder) {
  RecordsConfig records;
  config::read_section(table, records_tables(), records, config_folder);
  return records;
}

}  // namespace firetrack::app::records
