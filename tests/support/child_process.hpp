#pragma once
// A program started in the background for a test: its stderr read line by
// line as it runs, signals sent to it, its exit waited for with a deadline.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace firetrack::testing_support {

// A whole line of stderr and when the test read it.
struct TimedLine {
  std::chrono::steady_clock::time_point read_at;
  std::string text;
};

class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& argv);
  ~ChildProcess();  // kills it, if still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Reads stderr until a line containing `text` arrives (true) or the
  // deadline passes or the stream ends (false).
  bool wait_for_line(const std::string& text, std::chrono::milliseconds deadline);
  // Reads stderr for `duration` (less where the stream ends).
  void read_for(std::chrono::milliseconds duration);
  void send_signal(int signal_number);
  // The exit status once it exits within the deadline; -1 if killed by a
  // signal; nullopt if still running.
  std::optional<int> wait_for_exit(std::chrono::milliseconds deadline);
  // Everything read from stderr so far.
  const std::string& standard_error() const { return standard_error_; }
  // Every whole line read so far, stamped when it was read.
  const std::vector<TimedLine>& timed_lines() const { return timed_lines_; }
  pid_t pid() const { return pid_; }

 private:
  // True where it read something; false on a timeout or the end (then the
  // stream is closed).
  bool read_some(std::chrono::milliseconds timeout);
  pid_t pid_ = -1;
  int error_fd_ = -1;
  std::string standard_error_;
  std::size_t searched_ = 0;
  std::size_t stamped_ = 0;  // standard_error_ up to here is in timed_lines_
  std::vector<TimedLine> timed_lines_;
  bool exited_ = false;
};

}  // namespace firetrack::testing_support
