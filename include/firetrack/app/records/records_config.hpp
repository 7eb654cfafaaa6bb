#pragma once
// The [records] section: where the durable incident records go, how much
// of the disk they may take and how snapshots are encoded.

#include <filesystem>

namespace firetrack::app::records {

enum class SnapshotFormat { jpeg, png };

struct RecordsConfig {
  std::filesystem::path directory = "/var/lib/firetrack/incidents";
  // Oldest incident folders are removed beyond either limit (never the
  // current one).
  int max_incidents = 100;
  double max_total_mb = 2000.0;
  // While spraying, a snapshot every this many seconds (SnapshotSchedule).
  double snapshot_period_s = 5.0;
  SnapshotFormat snapshot_format = SnapshotFormat::jpeg;
  int jpeg_quality = 90;
  // A commit (one write, one fsync) starts at most this long after the
  // previous one while lines wait: a line is on the disk within this plus
  // the time its write and fsync take.
  int group_commit_ms = 50;
};

const char* name(SnapshotFormat format);

}  // namespace firetrack::app::records
