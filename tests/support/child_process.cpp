#include "child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <stdexcept>
#include <thread>

namespace firetrack::testing_support {

ChildProcess::ChildProcess(const std::vector<std::string>& argv) {
  std::array<int, 2> error{-1, -1};
  if (pipe2(error.data(), O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    dup2(error[1], STDERR_FILENO);
    const int null_fd = open("/dev/null", O_RDWR);
    dup2(null_fd, STDIN_FILENO);
    dup2(null_fd, STDOUT_FILENO);
    std::vector<char*> arguments;
    for (const std::string& argument : argv)
      arguments.push_back(const_cast<char*>(argument.c_str()));
    arguments.push_back(nullptr);
    execv(arguments[0], arguments.data());
    _exit(127);
  }
  close(error[1]);
  error_fd_ = error[0];
}

ChildProcess::~ChildProcess() {
  if (!exited_ && pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  if (error_fd_ >= 0) close(error_fd_);
}

bool ChildProcess::read_some(std::chrono::milliseconds timeout) {
  if (error_fd_ < 0) return false;
  pollfd stream{error_fd_, POLLIN, 0};
  if (poll(&stream, 1, static_cast<int>(timeout.count())) <= 0) return false;
  char buffer[4096];
  const ssize_t count = read(error_fd_, buffer, sizeof buffer);
  if (count <= 0) {
    close(error_fd_);
    error_fd_ = -1;
    return false;
  }
  standard_error_.append(buffer, static_cast<std::size_t>(count));
  const auto now = std::chrono::steady_clock::now();
  for (std::size_t end = standard_error_.find('\n', stamped_); end != std::string::npos;
       end = standard_error_.find('\n', stamped_)) {
    timed_lines_.push_back({now, standard_error_.substr(stamped_, end - stamped_)});
    stamped_ = end + 1;
  }
  return true;
}

void ChildProcess::read_for(std::chrono::milliseconds duration) {
  const auto until = std::chrono::steady_clock::now() + duration;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        until - std::chrono::steady_clock::now());
    if (left.count() <= 0) return;
    if (!read_some(std::min(left, std::chrono::milliseconds(20))) && error_fd_ < 0) return;
  }
}

bool ChildProcess::wait_for_line(const std::string& text, std::chrono::milliseconds deadline) {
  const auto until = std::chrono::steady_clock::now() + deadline;
  for (;;) {
    if (standard_error_.find(text, searched_) != std::string::npos) {
      searched_ = standard_error_.find(text, searched_) + text.size();
      return true;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        until - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    if (!read_some(std::min(left, std::chrono::milliseconds(100))) && error_fd_ < 0) return false;
  }
}

void ChildProcess::send_signal(int signal_number) {
  if (!exited_) kill(pid_, signal_number);
}

std::optional<int> ChildProcess::wait_for_exit(std::chrono::milliseconds deadline) {
  const auto until = std::chrono::steady_clock::now() + deadline;
  for (;;) {
    int status = 0;
    const pid_t done = waitpid(pid_, &status, WNOHANG);
    if (done == pid_) {
      exited_ = true;
      while (read_some(std::chrono::milliseconds(0))) {
      }
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    if (std::chrono::steady_clock::now() >= until) return std::nullopt;
    read_some(std::chrono::milliseconds(10));
  }
}

}  // namespace firetrack::testing_support
