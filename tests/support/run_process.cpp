#include "run_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <stdexcept>

namespace firetrack::testing_support {

namespace {

void close_if_open(int& descriptor) {
  if (descriptor >= 0) close(descriptor);
  descriptor = -1;
}

}  // namespace

std::string built_executable(const std::string& name) {
  return std::string(FIRETRACK_BINARY_DIR) + "/bin/" + name;
}

ProcessResult run_process(const std::vector<std::string>& argv, const std::string& standard_input) {
  std::array<int, 2> input{-1, -1};
  std::array<int, 2> output{-1, -1};
  std::array<int, 2> error{-1, -1};
  if (pipe2(input.data(), O_CLOEXEC) != 0 || pipe2(output.data(), O_CLOEXEC) != 0 ||
      pipe2(error.data(), O_CLOEXEC) != 0) {
    throw std::runtime_error("pipe2 failed");
  }
  const pid_t child = fork();
  if (child < 0) throw std::runtime_error("fork failed");
  if (child == 0) {
    dup2(input[0], STDIN_FILENO);
    dup2(output[1], STDOUT_FILENO);
    dup2(error[1], STDERR_FILENO);
    std::vector<char*> arguments;
    for (const std::string& argument : argv)
      arguments.push_back(const_cast<char*>(argument.c_str()));
    arguments.push_back(nullptr);
    execv(arguments[0], arguments.data());
    _exit(127);
  }
  close_if_open(input[0]);
  close_if_open(output[1]);
  close_if_open(error[1]);
  // Feed stdin, then read both outputs until the child closes them.
  std::size_t written = 0;
  while (written < standard_input.size()) {
    const ssize_t count =
        write(input[1], standard_input.data() + written, standard_input.size() - written);
    if (count <= 0) break;
    written += static_cast<std::size_t>(count);
  }
  close_if_open(input[1]);

  ProcessResult result;
  std::array<pollfd, 2> streams{pollfd{output[0], POLLIN, 0}, pollfd{error[0], POLLIN, 0}};
  std::array<std::string*, 2> sinks{&result.standard_output, &result.standard_error};
  int open_streams = 2;
  while (open_streams > 0) {
    if (poll(streams.data(), streams.size(), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (std::size_t index = 0; index < streams.size(); ++index) {
      if (streams[index].fd < 0 || streams[index].revents == 0) continue;
      char buffer[4096];
      const ssize_t count = read(streams[index].fd, buffer, sizeof buffer);
      if (count > 0) {
        sinks[index]->append(buffer, static_cast<std::size_t>(count));
      } else {
        close(streams[index].fd);
        streams[index].fd = -1;
        --open_streams;
      }
    }
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

}  // namespace firetrack::testing_support
