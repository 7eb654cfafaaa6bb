#include "firetrack/app/records/records_config.hpp"

namespace firetrack::app::records {

const char* name(SnapshotFormat format) { return format == SnapshotFormat::png ? "png" : "jpeg"; }

RecordsConfig read_records_config(config::TableReader& table,
                                  const std::filesystem::path& config_folder) {
  RecordsConfig records;
  const std::string directory = table.string_or("directory", records.directory.string());
  if (directory.empty()) {
    table.report("directory", "must not be empty");
  } else {
    const std::filesystem::path path(directory);
    records.directory = path.is_absolute() ? path : config_folder / path;
  }
  records.max_incidents =
      static_cast<int>(table.integer_or("max_incidents", records.max_incidents, 1, 100000));
  // 10 TB: beyond it the number is a unit slip, not a disk.
  records.max_total_mb =
      table.number_or("max_total_mb", records.max_total_mb, config::NumberRange::positive(1e7));
  records.snapshot_period_s = table.number_or("snapshot_period_s", records.snapshot_period_s,
                                              config::NumberRange::positive(3600.0));
  const std::string format =
      table.choice_or("snapshot_format", name(records.snapshot_format), {"jpeg", "png"});
  records.snapshot_format = format == "png" ? SnapshotFormat::png : SnapshotFormat::jpeg;
  records.jpeg_quality =
      static_cast<int>(table.integer_or("jpeg_quality", records.jpeg_quality, 1, 100));
  // Above 100 ms a line could sit in memory longer than the records promise.
  records.group_commit_ms =
      static_cast<int>(table.integer_or("group_commit_ms", records.group_commit_ms, 1, 100));
  table.reject_unknown_keys();
  return records;
}

}  // namespace firetrack::app::records
