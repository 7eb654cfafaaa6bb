#pragma once
// The events thread's work: the open incident's lines, kept in order until
// they are on the disk. Lines are appended in batches, each batch one
// write() in O_APPEND mode, and fsynced at most every group commit
// interval while there is new data; the file is always a prefix of the
// lines in order, so a crash leaves at most a torn last line. A failed
// operation is counted and retried later; a full disk also frees the
// oldest incident folder once per spell of failures.

#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "firetrack/app/records/record_files.hpp"
#include "jobs.hpp"
#include "space_keeper.hpp"
#include "status_board.hpp"

namespace firetrack::app::records::detail {

class EventWriter {
 public:
  using Clock = std::chrono::steady_clock;

  struct Settings {
    std::filesystem::path directory;
    Clock::duration group_commit;
    Clock::duration retry_after;
    std::size_t backlog_bytes;
  };

  EventWriter(Settings settings, RecordFiles& files, SpaceKeeper& space, StatusBoard& status);
  ~EventWriter();
  EventWriter(const EventWriter&) = delete;
  EventWriter& operator=(const EventWriter&) = delete;

  void take(EventItem&& item);
  // Adds a records_dropped line where events were lost since the last one.
  void note_drops();
  // Writes and fsyncs where due (at once where `urgent`), retrying after a
  // failure once retry_after has passed.
  void service(Clock::time_point now, bool urgent);
  // Nothing waits for the disk.
  bool idle() const;
  // When service() has something to do next; max() when idle.
  Clock::time_point next_due(bool urgent) const;

 private:
  struct Incident {
    std::uint64_t number = 0;
    std::string name;
    std::filesystem::path folder;
    std::uint64_t next_seq = 0;
    int fd = -1;
    std::uint64_t file_bytes = 0;             // what the file holds, as far as we wrote it
    bool rotated = false;                     // the limits applied once its folder existed
    std::optional<std::string> summary_text;  // ended: written once every line is
  };

  void begin(BeginJob&& job);
  void event(EventJob&& job);
  void end(EndJob&& job);
  void add_line(std::string line);
  // Gives up on the open incident's lines that are not on the disk yet.
  void abandon(const char* why);
  void close_file();

  void commit();
  bool open_file();
  bool write_lines();
  bool sync_lines();
  bool write_summary();
  void advance(std::size_t written_bytes);
  bool fail(int error, const std::string& what);
  std::vector<std::string> keep() const;
  std::filesystem::path events_path() const;

  Settings settings_;
  RecordFiles& files_;
  SpaceKeeper& space_;
  StatusBoard& status_;

  std::optional<Incident> incident_;
  std::deque<std::string> lines_;  // not yet fsynced, in order
  std::size_t written_lines_ = 0;  // whole lines at the front that are written
  std::size_t partial_bytes_ = 0;  // bytes of the next line that are written
  bool unsynced_ = false;          // written since the last fsync
  std::size_t backlog_bytes_ = 0;
  std::uint64_t drops_noted_ = 0;
  std::string batch_;
  Clock::time_point now_{};
  Clock::time_point last_commit_{};
  Clock::time_point retry_at_{};
  bool enospc_freed_ = false;
};

}  // namespace firetrack::app::records::detail
