#pragma once
// Worker processes, a few at a time: each job a program run with its
// output to a file, killed when it outlives its wall bound, so that a
// worker that crashes or hangs ends as that, never as a hung campaign.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace firetrack::campaign {

struct ProcessJob {
  std::vector<std::string> argv;   // argv[0] a path; no shell
  std::filesystem::path log_file;  // its stdout and stderr
};

struct ProcessEnd {
  enum class How {
    exited,       // with exit_code
    signalled,    // killed by signal_number (a crash)
    timed_out,    // outlived the wall bound and was killed
    not_started,  // fork failed or the program could not be run (exit 127)
  };
  How how = How::exited;
  int exit_code = 0;
  int signal_number = 0;
  double wall_s = 0.0;
  // "exit status 1", "killed by signal 11 (Segmentation fault)", ...
  std::string describe() const;
};

// Runs every job, at most `parallel` at once, in order of index; a job
// still running `timeout_s` of wall time after it started is killed
// (SIGKILL). `on_end(index, end)` is called as each ends, in the order they
// end. The workers die with the calling process (PR_SET_PDEATHSIG).
void run_processes(const std::vector<ProcessJob>& jobs, int parallel, double timeout_s,
                   const std::function<void(std::size_t, const ProcessEnd&)>& on_end);

}  // namespace firetrack::campaign
