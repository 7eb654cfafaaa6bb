#include "firetrack/campaign/process_pool.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <optional>
#include <thread>

namespace firetrack::campaign {
namespace {

using Clock = std::chrono::steady_clock;

// How often the pool looks for workers that ended: short beside a trial,
// long beside a wake-up's cost.
constexpr std::chrono::milliseconds kPollPeriod{20};
constexpr int kExecFailed = 127;

struct Running {
  std::size_t index;
  pid_t pid;
  Clock::time_point started;
};

// Everything the child needs, made before fork: between fork and exec only
// async-signal-safe calls are allowed.
struct Prepared {
  std::vector<std::string> argv;
  std::vector<char*> pointers;
  std::string log_file;

  explicit Prepared(const ProcessJob& job) : argv(job.argv), log_file(job.log_file.string()) {
    for (std::string& argument : argv) pointers.push_back(argument.data());
    pointers.push_back(nullptr);
  }
};

pid_t start(const ProcessJob& job) {
  Prepared prepared(job);
  if (prepared.argv.empty()) return -1;
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid != 0) return pid;  // the parent, or -1
  // The child: gone with its parent, output to the log, no input.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(kExecFailed);
  const int log = ::open(prepared.log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int nothing = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (log < 0 || nothing < 0) ::_exit(kExecFailed);
  ::dup2(nothing, STDIN_FILENO);
  ::dup2(log, STDOUT_FILENO);
  ::dup2(log, STDERR_FILENO);
  ::execv(prepared.pointers[0], prepared.pointers.data());
  static const char message[] = "worker: could not run the program\n";
  (void)!::write(STDERR_FILENO, message, sizeof message - 1);
  ::_exit(kExecFailed);
}

ProcessEnd end_from_status(int status, double wall_s) {
  ProcessEnd end;
  end.wall_s = wall_s;
  if (WIFSIGNALED(status)) {
    end.how = ProcessEnd::How::signalled;
    end.signal_number = WTERMSIG(status);
  } else {
    end.exit_code = WEXITSTATUS(status);
    end.how = end.exit_code == kExecFailed ? ProcessEnd::How::not_started : ProcessEnd::How::exited;
  }
  return end;
}

double seconds_since(Clock::time_point started) {
  return std::chrono::duration<double>(Clock::now() - started).count();
}

pid_t wait_for(pid_t pid, int& status, int options) {
  for (;;) {
    const pid_t waited = ::waitpid(pid, &status, options);
    if (waited >= 0 || errno != EINTR) return waited;
  }
}

}  // namespace

std::string ProcessEnd::describe() const {
  switch (how) {
    case How::exited:
      return "exit status " + std::to_string(exit_code);
    case How::signalled:
      return "killed by signal " + std::to_string(signal_number) + " (" +
             ::strsignal(signal_number) + ")";
    case How::timed_out:
      return "no result after " + std::to_string(static_cast<long long>(wall_s)) +
             " s of wall time: killed";
    case How::not_started:
      return "the worker could not be started";
  }
  return "unknown";
}

void run_processes(const std::vector<ProcessJob>& jobs, int parallel, double timeout_s,
                   const std::function<void(std::size_t, const ProcessEnd&)>& on_end) {
  const std::size_t at_once = static_cast<std::size_t>(std::max(parallel, 1));
  std::vector<Running> running;
  std::size_t next = 0;
  while (next < jobs.size() || !running.empty()) {
    while (next < jobs.size() && running.size() < at_once) {
      const std::size_t index = next++;
      const pid_t pid = start(jobs[index]);
      if (pid < 0) {
        ProcessEnd end;
        end.how = ProcessEnd::How::not_started;
        on_end(index, end);
        continue;
      }
      running.push_back({index, pid, Clock::now()});
    }
    bool any_ended = false;
    for (auto worker = running.begin(); worker != running.end();) {
      int status = 0;
      const pid_t waited = wait_for(worker->pid, status, WNOHANG);
      const double wall_s = seconds_since(worker->started);
      std::optional<ProcessEnd> end;
      if (waited == worker->pid) {
        end = end_from_status(status, wall_s);
      } else if (waited < 0) {
        // Not ours any more (reaped elsewhere): nothing to learn from it.
        end = ProcessEnd{ProcessEnd::How::not_started, 0, 0, wall_s};
      } else if (wall_s > timeout_s) {
        ::kill(worker->pid, SIGKILL);
        wait_for(worker->pid, status, 0);
        end = ProcessEnd{ProcessEnd::How::timed_out, 0, SIGKILL, wall_s};
      }
      if (!end) {
        ++worker;
        continue;
      }
      const std::size_t index = worker->index;
      worker = running.erase(worker);
      any_ended = true;
      on_end(index, *end);
    }
    if (!any_ended && !running.empty()) std::this_thread::sleep_for(kPollPeriod);
  }
}

}  // namespace firetrack::campaign
