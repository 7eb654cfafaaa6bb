// kill -9 in the middle of an incident: the events file holds whole lines
// with consecutive seq (at most a torn last line, which read_events
// discards), and every line the child counted as fsynced is there.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <thread>

#include "firetrack/app/records/incident_log.hpp"
#include "test_support.hpp"

namespace firetrack::app::records {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
namespace fs = std::filesystem;

// The child: events for ever, reporting events_written down the pipe.
[[noreturn]] void run_child(const fs::path& directory, int report_fd) {
  {
    RecordsConfig config = testing::config_in(directory);
    IncidentLog log(config);
    const RecordTime now = RecordTime::now();
    log.begin_incident(now.monotonic, now.wall);
    for (std::uint64_t index = 0;; ++index) {
      log.event("tick", {{"n", index}, {"padding", std::string(64 + index % 37, 'p')}});
      if (index % 20 == 0) {
        const std::uint64_t written = log.status().events_written;
        if (::write(report_fd, &written, sizeof written) < 0) break;
      }
      std::this_thread::sleep_for(200us);
    }
  }
  ::_exit(0);
}

fs::path only_events_file(const fs::path& directory) {
  for (const auto& entry : fs::directory_iterator(directory)) {
    if (entry.is_directory()) return entry.path() / "events.jsonl";
  }
  return {};
}

TEST(KillDurability, AfterSigkillEveryLineIsWholeAndNoneIsMissing) {
  testing::TempDir dir;
  int pipe_fds[2];
  ASSERT_EQ(::pipe2(pipe_fds, O_CLOEXEC), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(pipe_fds[0]);
    run_child(dir.path(), pipe_fds[1]);
  }
  ::close(pipe_fds[1]);
  ::fcntl(pipe_fds[0], F_SETFL, O_NONBLOCK);

  std::uint64_t reported_written = 0;
  const auto drain_reports = [&] {
    std::uint64_t value = 0;
    while (::read(pipe_fds[0], &value, sizeof value) == sizeof value) reported_written = value;
  };
  const bool enough = testing::wait_until(
      [&] {
        drain_reports();
        const fs::path path = only_events_file(dir.path());
        return reported_written > 0 && !path.empty() && fs::exists(path) &&
               read_events(path).lines.size() >= 300;
      },
      10s);
  drain_reports();
  ::kill(child, SIGKILL);
  int child_status = 0;
  ASSERT_EQ(::waitpid(child, &child_status, 0), child);
  ::close(pipe_fds[0]);
  ASSERT_TRUE(enough) << "the child did not write and fsync 300 lines";
  EXPECT_TRUE(WIFSIGNALED(child_status));

  const EventsRead read = read_events(only_events_file(dir.path()));
  ASSERT_TRUE(read.error.empty()) << read.error;
  ASSERT_GE(read.lines.size(), 300u);
  EXPECT_GE(read.lines.size(), reported_written);  // fsynced lines are never lost
  for (std::size_t index = 0; index < read.lines.size(); ++index) {
    ASSERT_TRUE(json::accept(read.lines[index])) << "line " << index << ": " << read.lines[index];
    const json line = json::parse(read.lines[index]);
    ASSERT_EQ(line["seq"], index) << "a gap or a repeat at line " << index;
  }
}

}  // namespace
}  // namespace firetrack::app::records
