#pragma once
// Durable incident records: one folder per incident (alarm to back in
// idle) with its events.jsonl, annotated snapshots and summary.json; see
// docs/records.md. The calls below are made by the control thread: each
// one is a copy into a bounded lock-free queue and never blocks on the
// disk or throws; when a queue or the snapshot pool is full the item is
// dropped and counted. Two threads of its own do the rest: one appends the
// lines and fsyncs them (group commit), one annotates, encodes and writes
// the snapshots.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>
#include <string>
#include <string_view>

#include "firetrack/app/records/record_files.hpp"
#include "firetrack/app/records/records_config.hpp"
#include "firetrack/app/records/snapshot_marks.hpp"
#include "firetrack/hal/clock.hpp"

namespace firetrack::app::records {

// When something happened, on both clocks: monotonic to measure, wall to
// read.
struct RecordTime {
  hal::Timestamp monotonic{};
  std::chrono::system_clock::time_point wall{};

  static RecordTime now();
};

struct IncidentLogStatus {
  std::uint64_t events_written = 0;  // lines on disk and fsynced, the log's own included
  std::uint64_t events_dropped = 0;  // queue or backlog full, incident abandoned
  std::uint64_t snapshots_written = 0;
  std::uint64_t snapshots_dropped = 0;  // pool full, bad image, encode or write failed, no room
  std::uint64_t write_errors = 0;       // failed file operations (each retry counts)
  std::uint64_t calls_outside_incident = 0;  // event() or snapshot() with no incident open
  std::string last_error;                    // empty until the first error
  std::string current_folder;                // empty between incidents
};

// The log's fixed sizes, chosen so that a normal incident (about 25
// events a second at its peak) never fills them.
struct IncidentLogSizes {
  std::size_t event_queue = 1024;        // rounded up to a power of two
  std::size_t backlog_bytes = 4u << 20;  // lines held while the disk refuses them
  std::size_t snapshot_slots = 3;
  // Each slot is preallocated at this size and type; a frame of another
  // size reallocates its slot once.
  cv::Size snapshot_size_px{1280, 720};
  int snapshot_type = CV_8UC3;
  // After a failed file operation, the next attempt.
  std::chrono::milliseconds retry_after{100};
};

class IncidentLog {
 public:
  // Construct at start-up: it lists the records directory to number the
  // next incident after the ones already there. Nothing here throws on a
  // bad disk; errors show in status().
  explicit IncidentLog(RecordsConfig config, RecordFiles& files = posix_record_files(),
                       IncidentLogSizes sizes = {});
  // Writes what it can (a second at most), then stops its threads.
  ~IncidentLog();
  IncidentLog(const IncidentLog&) = delete;
  IncidentLog& operator=(const IncidentLog&) = delete;

  // --- the control thread's calls: non-blocking, never throwing ---

  // Opens an incident (ending one still open) and returns its folder's
  // name, e.g. "2026-12-14T20-31-05Z-0007"; empty if it could not be queued.
  std::string begin_incident(hal::Timestamp monotonic,
                             std::chrono::system_clock::time_point wall) noexcept;
  // One line of events.jsonl; `fields` (an object) adds to seq, t_mono_s,
  // t_wall and kind. False where dropped or no incident is open.
  bool event(std::string_view kind, nlohmann::json fields = nlohmann::json::object()) noexcept;
  bool event(const RecordTime& at, std::string_view kind, nlohmann::json fields) noexcept;
  // Copies `image` (8-bit, 1, 3 or 4 channels) into a free slot of the
  // pool; the marks and caption are drawn later, by the snapshot thread.
  // A "snapshot" line names the file. False where dropped.
  bool snapshot(const cv::Mat& image, SnapshotMarks marks, std::string caption) noexcept;
  bool snapshot(const RecordTime& at, const cv::Mat& image, SnapshotMarks marks,
                std::string caption) noexcept;
  // Closes the incident; `summary` becomes its summary.json (atomically).
  bool end_incident(nlohmann::json summary) noexcept;

  // --- any thread ---

  IncidentLogStatus status() const;
  // Blocks the caller: everything queued before the call written and
  // fsynced, snapshots included, or the deadline passed. True when done.
  bool flush_for_shutdown(std::chrono::steady_clock::duration deadline);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace firetrack::app::records
