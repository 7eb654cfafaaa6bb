#include "firetrack/app/daemon/journal_log.hpp"

#include <spdlog/async.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

namespace firetrack::app {
namespace {

// Distinct messages remembered for the repeat check; beyond this the memory
// starts afresh (a flood of distinct messages is printed, not remembered).
constexpr std::size_t kRememberedMessages = 256;
constexpr std::size_t kQueuedMessages = 8192;

void write_stderr(const std::string& line) {
  // One write per line, so that lines from elsewhere never interleave.
  const char* data = line.data();
  std::size_t left = line.size();
  while (left > 0) {
    const ssize_t written = ::write(STDERR_FILENO, data, left);
    if (written <= 0) return;  // nowhere to log to: nothing better to do
    data += written;
    left -= static_cast<std::size_t>(written);
  }
}

}  // namespace

int journal_priority(spdlog::level::level_enum level) {
  switch (level) {
    case spdlog::level::critical:
      return 2;
    case spdlog::level::err:
      return 3;
    case spdlog::level::warn:
      return 4;
    case spdlog::level::info:
      return 6;
    default:
      return 7;
  }
}

JournalSink::JournalSink(std::chrono::duration<double> repeat_window,
                         std::function<void(const std::string&)> write, Clock clock)
    : repeat_window_(repeat_window), write_(std::move(write)), clock_(std::move(clock)) {}

void JournalSink::sink_it_(const spdlog::details::log_msg& message) {
  const std::string_view text(message.payload.data(), message.payload.size());
  const auto now = clock_();
  std::uint64_t held_back = 0;
  if (auto found = seen_.find(text); found != seen_.end()) {
    if (now - found->second.printed_at < repeat_window_) {
      ++found->second.held_back;
      return;
    }
    held_back = found->second.held_back;
    found->second = {now, 0, message.level};
  } else {
    if (seen_.size() >= kRememberedMessages) {
      write_held_back();
      seen_.clear();
    }
    seen_.emplace(std::string(text), Seen{now, 0, message.level});
  }
  // fmt, not chained string appends: GCC 12 raises a false -Wrestrict on
  // those at -O3 (see config_error.cpp).
  write_(held_back > 0 ? fmt::format("<{}>{} (and {} times more before)\n",
                                     journal_priority(message.level), text, held_back)
                       : fmt::format("<{}>{}\n", journal_priority(message.level), text));
}

void JournalSink::write_held_back() {
  for (auto& [text, seen] : seen_) {
    if (seen.held_back == 0) continue;
    write_(fmt::format("<{}>{} (and {} times more since, not printed until now)\n",
                       journal_priority(seen.level), text, seen.held_back));
    seen.held_back = 0;
  }
}

void JournalSink::report_held_back() {
  const std::lock_guard lock(mutex_);
  write_held_back();
}

namespace {
std::shared_ptr<JournalSink> g_journal_sink;
}  // namespace

void start_journal_logging(const DaemonConfig& config) {
  spdlog::init_thread_pool(kQueuedMessages, 1);
  auto sink = g_journal_sink =
      std::make_shared<JournalSink>(std::chrono::duration<double>(config.log_repeat_window_s),
                                    write_stderr, [] { return std::chrono::steady_clock::now(); });
  auto logger = std::make_shared<spdlog::async_logger>(
      "firetrackd", sink, spdlog::thread_pool(), spdlog::async_overflow_policy::overrun_oldest);
  logger->set_level(
      spdlog::level::from_str(config.log_level == "warning" ? "warn" : config.log_level));
  spdlog::set_default_logger(logger);
}

void stop_journal_logging() {
  // shutdown() drains the queue first: what it held is sunk before the
  // held-back report.
  spdlog::shutdown();
  if (g_journal_sink) g_journal_sink->report_held_back();
  g_journal_sink.reset();
}

}  // namespace firetrack::app
