#include "firetrack/app/records/incident_log.hpp"

#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "annotate.hpp"
#include "bounded_queue.hpp"
#include "event_writer.hpp"
#include "firetrack/hal/monotonic_clock.hpp"
#include "jobs.hpp"
#include "record_names.hpp"
#include "snapshot_writer.hpp"
#include "space_keeper.hpp"
#include "status_board.hpp"
#include "wakeup.hpp"

namespace firetrack::app::records {

using detail::EventItem;
using detail::SnapshotJob;
using Clock = std::chrono::steady_clock;

RecordTime RecordTime::now() { return {hal::monotonic_now(), std::chrono::system_clock::now()}; }

namespace {

// Cells of the event queue only the start and end of incidents may use,
// so that a queue full of events still takes them.
constexpr std::size_t kReservedForIncidents = 16;
// The writer threads wake at least this often, whatever happens.
constexpr auto kIdleWake = std::chrono::seconds(1);
// On destruction, how long the events thread keeps trying to write.
constexpr auto kStopGrace = std::chrono::seconds(1);

// One preallocated image of the snapshot pool; `busy` from the moment the
// control thread claims it until the snapshot thread has drawn it.
struct SnapshotSlot {
  std::atomic<bool> busy{false};
  cv::Mat image;
};

}  // namespace

struct IncidentLog::Impl {
  Impl(RecordsConfig config_value, RecordFiles& files_value, IncidentLogSizes sizes_value)
      : config(std::move(config_value)),
        files(files_value),
        sizes(sizes_value),
        space(config.directory, config.max_incidents,
              static_cast<std::uint64_t>(config.max_total_mb * 1024.0 * 1024.0), files, status),
        events(std::max(sizes.event_queue, kReservedForIncidents * 2)),
        snapshots(std::max<std::size_t>(sizes.snapshot_slots, 1)),
        slots(std::max<std::size_t>(sizes.snapshot_slots, 1)) {
    for (SnapshotSlot& slot : slots) {
      // Touched now, so that the control thread's first copy takes no page faults.
      slot.image.create(sizes.snapshot_size_px, sizes.snapshot_type);
      slot.image.setTo(cv::Scalar::all(0));
    }
    next_number = space.highest_number() + 1;
  }

  void run_events();
  void run_snapshots();
  void publish_events(std::uint64_t durable);
  void publish_snapshot_done();
  bool push_event(EventItem& item, std::size_t keep_free);

  RecordsConfig config;
  RecordFiles& files;
  IncidentLogSizes sizes;
  detail::StatusBoard status;
  detail::SpaceKeeper space;
  detail::BoundedQueue<EventItem> events;
  detail::BoundedQueue<SnapshotJob> snapshots;
  std::vector<SnapshotSlot> slots;
  detail::Wakeup events_wake;
  detail::Wakeup snapshots_wake;
  std::atomic<bool> stopping{false};

  // The control thread's side.
  std::uint64_t next_number = 1;
  std::atomic<std::uint64_t> open_incident{0};  // 0: none
  std::filesystem::path open_folder;
  std::uint64_t next_snapshot_index = 1;

  // Progress, for flush_for_shutdown.
  std::atomic<std::uint64_t> events_pushed{0};
  std::atomic<std::uint64_t> snapshots_pushed{0};
  std::atomic<std::uint64_t> flush_target{0};
  std::mutex progress_mutex;
  std::condition_variable progress_changed;
  std::uint64_t events_durable = 0;  // under progress_mutex
  std::uint64_t snapshots_done = 0;  // under progress_mutex

  std::thread events_thread;
  std::thread snapshot_thread;
};

bool IncidentLog::Impl::push_event(EventItem& item, std::size_t keep_free) {
  if (!events.try_push(item, keep_free)) return false;
  events_pushed.fetch_add(1, std::memory_order_release);
  events_wake.signal();
  return true;
}

void IncidentLog::Impl::publish_events(std::uint64_t durable) {
  {
    const std::lock_guard lock(progress_mutex);
    if (durable <= events_durable) return;
    events_durable = durable;
  }
  progress_changed.notify_all();
}

void IncidentLog::Impl::publish_snapshot_done() {
  {
    const std::lock_guard lock(progress_mutex);
    ++snapshots_done;
  }
  progress_changed.notify_all();
}

void IncidentLog::Impl::run_events() {
  detail::EventWriter writer({config.directory, std::chrono::milliseconds(config.group_commit_ms),
                              sizes.retry_after, sizes.backlog_bytes},
                             files, space, status);
  std::uint64_t popped = 0;
  std::uint64_t durable = 0;
  std::optional<Clock::time_point> stop_deadline;
  for (;;) {
    const bool urgent = stop_deadline || flush_target.load(std::memory_order_acquire) > durable;
    const auto due = writer.next_due(urgent);  // min() or max() at the extremes
    const auto now = Clock::now();
    if (due > now) events_wake.wait_for(std::min<Clock::duration>(due - now, kIdleWake));
    try {
      EventItem item;
      while (events.try_pop(item)) {
        ++popped;
        writer.take(std::move(item));
      }
      writer.note_drops();
      const bool now_urgent = stop_deadline || stopping.load() ||
                              flush_target.load(std::memory_order_acquire) > durable;
      writer.service(Clock::now(), now_urgent);
    } catch (const std::exception& error) {
      status.problem(std::string("events thread: ") + error.what());
    }
    if (writer.idle()) {
      durable = popped;
      publish_events(durable);
    }
    if (stopping.load()) {
      const auto stop_now = Clock::now();
      if (!stop_deadline) stop_deadline = stop_now + kStopGrace;
      if (writer.idle() || stop_now >= *stop_deadline) break;
    }
  }
}

void IncidentLog::Impl::run_snapshots() {
  detail::SnapshotWriter writer(config.snapshot_format, config.jpeg_quality, files, space, status);
  for (;;) {
    snapshots_wake.wait_for(kIdleWake);
    SnapshotJob job;
    while (snapshots.try_pop(job)) {
      SnapshotSlot& slot = slots[job.slot];
      try {
        writer.render(slot.image, job);
        slot.busy.store(false, std::memory_order_release);
        writer.write(job);
      } catch (const std::exception& error) {
        slot.busy.store(false, std::memory_order_release);
        status.snapshots_dropped.fetch_add(1, std::memory_order_relaxed);
        status.problem("snapshot " + job.file_name + ": " + error.what());
      }
      publish_snapshot_done();
    }
    if (stopping.load()) break;
  }
}

IncidentLog::IncidentLog(RecordsConfig config, RecordFiles& files, IncidentLogSizes sizes)
    : impl_(std::make_unique<Impl>(std::move(config), files, sizes)) {
  impl_->events_thread = std::thread([this] { impl_->run_events(); });
  impl_->snapshot_thread = std::thread([this] { impl_->run_snapshots(); });
}

IncidentLog::~IncidentLog() {
  impl_->stopping.store(true);
  impl_->events_wake.signal();
  impl_->snapshots_wake.signal();
  impl_->snapshot_thread.join();
  impl_->events_thread.join();
}

std::string IncidentLog::begin_incident(hal::Timestamp monotonic,
                                        std::chrono::system_clock::time_point wall) noexcept {
  try {
    if (impl_->open_incident.load() != 0) {
      end_incident({{"complete", false}, {"reason", "a new incident began before this one ended"}});
    }
    const std::uint64_t number = impl_->next_number++;
    std::string name = detail::incident_folder_name(wall, number);
    impl_->space.protect_from(number);
    EventItem item = detail::BeginJob{number, name, RecordTime{monotonic, wall}};
    if (!impl_->push_event(item, 0)) {
      impl_->status.events_dropped.fetch_add(1, std::memory_order_relaxed);
      return {};
    }
    impl_->open_folder = impl_->config.directory / name;
    impl_->next_snapshot_index = 1;
    impl_->open_incident.store(number);
    impl_->status.set_current_folder(name);
    return name;
  } catch (...) {
    return {};
  }
}

bool IncidentLog::event(std::string_view kind, nlohmann::json fields) noexcept {
  return event(RecordTime::now(), kind, std::move(fields));
}

bool IncidentLog::event(const RecordTime& at, std::string_view kind,
                        nlohmann::json fields) noexcept {
  const std::uint64_t incident = impl_->open_incident.load(std::memory_order_relaxed);
  if (incident == 0) {
    impl_->status.calls_outside_incident.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  try {
    EventItem item = detail::EventJob{incident, at, std::string(kind), std::move(fields)};
    if (impl_->push_event(item, kReservedForIncidents)) return true;
  } catch (...) {
  }
  impl_->status.events_dropped.fetch_add(1, std::memory_order_relaxed);
  return false;
}

bool IncidentLog::snapshot(const cv::Mat& image, SnapshotMarks marks,
                           std::string caption) noexcept {
  return snapshot(RecordTime::now(), image, std::move(marks), std::move(caption));
}

bool IncidentLog::snapshot(const RecordTime& at, const cv::Mat& image, SnapshotMarks marks,
                           std::string caption) noexcept {
  Impl& impl = *impl_;
  if (impl.open_incident.load(std::memory_order_relaxed) == 0) {
    impl.status.calls_outside_incident.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  std::size_t slot = impl.slots.size();
  if (detail::snapshot_image_usable(image)) {
    for (std::size_t index = 0; index < impl.slots.size(); ++index) {
      bool expected = false;
      if (impl.slots[index].busy.compare_exchange_strong(expected, true,
                                                         std::memory_order_acquire)) {
        slot = index;
        break;
      }
    }
  }
  if (slot == impl.slots.size()) {
    impl.status.snapshots_dropped.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  try {
    image.copyTo(impl.slots[slot].image);
    std::string file_name = detail::snapshot_file_name(
        impl.next_snapshot_index++, detail::snapshot_extension(impl.config.snapshot_format));
    nlohmann::json fields = {{"file", file_name}, {"caption", caption}};
    SnapshotJob job{slot, impl.open_folder, std::move(file_name), std::move(marks),
                    std::move(caption)};
    if (impl.snapshots.try_push(job)) {
      impl.snapshots_pushed.fetch_add(1, std::memory_order_release);
      impl.snapshots_wake.signal();
      event(at, "snapshot", std::move(fields));
      return true;
    }
  } catch (...) {
  }
  impl.slots[slot].busy.store(false, std::memory_order_release);
  impl.status.snapshots_dropped.fetch_add(1, std::memory_order_relaxed);
  return false;
}

bool IncidentLog::end_incident(nlohmann::json summary) noexcept {
  const std::uint64_t incident = impl_->open_incident.exchange(0);
  if (incident == 0) return false;
  try {
    impl_->status.set_current_folder({});
    EventItem item = detail::EndJob{incident, std::move(summary)};
    if (impl_->push_event(item, 0)) return true;
  } catch (...) {
  }
  impl_->status.events_dropped.fetch_add(1, std::memory_order_relaxed);
  return false;
}

IncidentLogStatus IncidentLog::status() const { return impl_->status.read(); }

bool IncidentLog::flush_for_shutdown(std::chrono::steady_clock::duration deadline) {
  const auto until = Clock::now() + deadline;
  const std::uint64_t events_target = impl_->events_pushed.load(std::memory_order_acquire);
  const std::uint64_t snapshots_target = impl_->snapshots_pushed.load(std::memory_order_acquire);
  std::uint64_t previous = impl_->flush_target.load();
  while (previous < events_target &&
         !impl_->flush_target.compare_exchange_weak(previous, events_target)) {
  }
  impl_->events_wake.signal();
  impl_->snapshots_wake.signal();
  std::unique_lock lock(impl_->progress_mutex);
  return impl_->progress_changed.wait_until(lock, until, [&] {
    return impl_->events_durable >= events_target && impl_->snapshots_done >= snapshots_target;
  });
}

}  // namespace firetrack::app::records
