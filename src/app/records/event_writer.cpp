#include "event_writer.hpp"

#include <cerrno>

#include "event_line.hpp"
#include "firetrack/common/durable_file.hpp"
#include "firetrack/common/errno_text.hpp"

namespace firetrack::app::records::detail {

EventWriter::EventWriter(Settings settings, RecordFiles& files, SpaceKeeper& space,
                         StatusBoard& status)
    : settings_(std::move(settings)), files_(files), space_(space), status_(status) {}

EventWriter::~EventWriter() { close_file(); }

void EventWriter::take(EventItem&& item) {
  if (auto* begin_job = std::get_if<BeginJob>(&item)) begin(std::move(*begin_job));
  if (auto* event_job = std::get_if<EventJob>(&item)) event(std::move(*event_job));
  if (auto* end_job = std::get_if<EndJob>(&item)) end(std::move(*end_job));
}

void EventWriter::begin(BeginJob&& job) {
  if (incident_ && !idle()) {
    // The previous incident's last lines and summary, at once: one try,
    // as the new incident's lines must not wait behind a broken disk.
    now_ = Clock::now();
    commit();
  }
  if (incident_ && !idle()) abandon("a new incident began before its lines reached the disk");
  close_file();
  Incident incident;
  incident.number = job.incident;
  incident.name = job.folder_name;
  incident.folder = settings_.directory / job.folder_name;
  incident_ = std::move(incident);
  drops_noted_ = status_.events_dropped.load(std::memory_order_relaxed);
  last_commit_ = {};  // the first lines go to the disk at once
  add_line(event_line(incident_->next_seq++, job.at, "incident_begin",
                      {{"folder", job.folder_name}, {"format", "firetrack-records/1"}}));
}

void EventWriter::event(EventJob&& job) {
  // An event queued for an incident that is not the open one (its start
  // could not be queued) has nowhere to go.
  if (!incident_ || incident_->number != job.incident || incident_->summary_text) {
    status_.events_dropped.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (backlog_bytes_ >= settings_.backlog_bytes) {
    status_.events_dropped.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  add_line(event_line(incident_->next_seq++, job.at, job.kind, job.fields));
}

void EventWriter::end(EndJob&& job) {
  if (!incident_ || incident_->number != job.incident || incident_->summary_text) return;
  incident_->summary_text = dump_json(job.summary, 2) + "\n";
}

void EventWriter::add_line(std::string line) {
  backlog_bytes_ += line.size();
  lines_.push_back(std::move(line));
}

void EventWriter::note_drops() {
  if (!incident_ || incident_->summary_text || backlog_bytes_ >= settings_.backlog_bytes) return;
  const std::uint64_t dropped = status_.events_dropped.load(std::memory_order_relaxed);
  if (dropped <= drops_noted_) return;
  add_line(event_line(incident_->next_seq++, RecordTime::now(), "records_dropped",
                      {{"events", dropped - drops_noted_}}));
  drops_noted_ = dropped;
}

void EventWriter::abandon(const char* why) {
  if (!lines_.empty() || (incident_ && incident_->summary_text)) {
    status_.events_dropped.fetch_add(lines_.size(), std::memory_order_relaxed);
    status_.problem(incident_->name + ": " + std::to_string(lines_.size()) +
                    " lines not on the disk" + (incident_->summary_text ? " and the summary" : "") +
                    " given up: " + why);
  }
  close_file();
  lines_.clear();
  written_lines_ = 0;
  partial_bytes_ = 0;
  unsynced_ = false;
  backlog_bytes_ = 0;
  incident_.reset();
}

void EventWriter::close_file() {
  if (!incident_ || incident_->fd < 0) return;
  if (const int error = files_.close(incident_->fd); error != 0) {
    status_.write_failed("close " + events_path().string() + ": " + errno_text(error));
  }
  incident_->fd = -1;
}

bool EventWriter::idle() const {
  return !incident_ || (lines_.empty() && !unsynced_ && !incident_->summary_text);
}

EventWriter::Clock::time_point EventWriter::next_due(bool urgent) const {
  if (idle()) return Clock::time_point::max();
  const Clock::time_point due = urgent || incident_->summary_text
                                    ? Clock::time_point::min()
                                    : last_commit_ + settings_.group_commit;
  return std::max(due, retry_at_);
}

void EventWriter::service(Clock::time_point now, bool urgent) {
  now_ = now;
  if (idle() || now < next_due(urgent)) return;
  last_commit_ = now;
  commit();
}

void EventWriter::commit() {
  if (!open_file()) return;
  if (written_lines_ < lines_.size() && !write_lines()) return;
  if (unsynced_ && !sync_lines()) return;
  if (lines_.empty() && incident_->summary_text && !write_summary()) return;
  enospc_freed_ = false;  // the spell of failures, if any, is over
}

std::filesystem::path EventWriter::events_path() const {
  return incident_->folder / "events.jsonl";
}

std::vector<std::string> EventWriter::keep() const {
  return incident_ ? std::vector<std::string>{incident_->name} : std::vector<std::string>{};
}

bool EventWriter::open_file() {
  if (incident_->fd >= 0) return true;
  if (const int error = files_.make_directories(incident_->folder); error != 0) {
    return fail(error, "create " + incident_->folder.string());
  }
  if (!incident_->rotated) {
    // The new folder's name made durable, then the oldest ones rotated out.
    if (const int error = files_.sync_directory(settings_.directory); error != 0) {
      status_.write_failed("fsync " + settings_.directory.string() + ": " + errno_text(error));
    }
    space_.make_room(0, keep());
    incident_->rotated = true;
  }
  int fd = -1;
  std::uint64_t size_bytes = 0;
  if (const int error = files_.open_append(events_path(), fd, size_bytes); error != 0) {
    return fail(error, "open " + events_path().string());
  }
  incident_->fd = fd;
  if (size_bytes == 0) {
    // A new file (the first, or after the folder was removed): every line
    // not yet fsynced is written again, from its start.
    written_lines_ = 0;
    partial_bytes_ = 0;
    if (const int error = files_.sync_directory(incident_->folder); error != 0) {
      status_.write_failed("fsync " + incident_->folder.string() + ": " + errno_text(error));
    }
  } else if (size_bytes != incident_->file_bytes) {
    // Someone else's bytes: end whatever line they left open, so that ours
    // start whole.
    written_lines_ = 0;
    partial_bytes_ = 0;
    lines_.push_front("\n");
    backlog_bytes_ += 1;
  }
  incident_->file_bytes = size_bytes;
  return true;
}

bool EventWriter::write_lines() {
  batch_.clear();
  batch_.append(lines_[written_lines_], partial_bytes_);
  for (std::size_t index = written_lines_ + 1; index < lines_.size(); ++index) {
    batch_ += lines_[index];
  }
  std::size_t written_bytes = 0;
  const int error = files_.write(incident_->fd, batch_.data(), batch_.size(), written_bytes);
  advance(written_bytes);
  if (error != 0) return fail(error, "write " + events_path().string());
  if (written_bytes == 0) return fail(ENOSPC, "write " + events_path().string());
  return true;
}

void EventWriter::advance(std::size_t written_bytes) {
  incident_->file_bytes += written_bytes;
  if (written_bytes > 0) unsynced_ = true;
  while (written_bytes > 0 && written_lines_ < lines_.size()) {
    const std::size_t remaining = lines_[written_lines_].size() - partial_bytes_;
    if (written_bytes < remaining) {
      partial_bytes_ += written_bytes;
      return;
    }
    written_bytes -= remaining;
    partial_bytes_ = 0;
    ++written_lines_;
  }
}

bool EventWriter::sync_lines() {
  if (const int error = files_.sync(incident_->fd); error != 0) {
    return fail(error, "fsync " + events_path().string());
  }
  bool is_linked = true;
  if (const int error = files_.linked(incident_->fd, is_linked); error != 0) {
    return fail(error, "fstat " + events_path().string());
  }
  if (!is_linked) {
    // The folder was removed under us: what this file held is gone, so the
    // lines not yet counted go to a new file in a new folder.
    close_file();
    incident_->file_bytes = 0;
    incident_->rotated = false;
    written_lines_ = 0;
    partial_bytes_ = 0;
    unsynced_ = false;
    return fail(ENOENT, events_path().string() + " was removed; writing it again");
  }
  unsynced_ = false;
  for (std::size_t index = 0; index < written_lines_; ++index) {
    backlog_bytes_ -= lines_.front().size();
    lines_.pop_front();
  }
  status_.events_written.fetch_add(written_lines_, std::memory_order_relaxed);
  written_lines_ = 0;
  return true;
}

bool EventWriter::write_summary() {
  const std::string& text = *incident_->summary_text;
  if (const auto failure = write_file_durably(files_, incident_->folder / "summary.json", text)) {
    return fail(failure->error, failure->operation);
  }
  const std::vector<std::string> ended = keep();
  close_file();
  incident_.reset();
  space_.make_room(0, ended);
  return true;
}

bool EventWriter::fail(int error, const std::string& what) {
  status_.write_failed(what + ": " + errno_text(error));
  retry_at_ = now_ + settings_.retry_after;
  if (error == ENOSPC && !enospc_freed_) {
    enospc_freed_ = true;
    if (space_.free_oldest(keep())) retry_at_ = now_;  // room made: try again at once
  }
  return false;
}

}  // namespace firetrack::app::records::detail
