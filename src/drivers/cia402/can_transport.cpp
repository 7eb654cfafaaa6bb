#include "firetrack/drivers/cia402/can_transport.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

#include "firetrack/common/errno_text.hpp"

namespace firetrack::drivers {

namespace {

// What failed and errno as text (thread-safe: the bus threads of two axes
// may fail at once).
std::string failure_text(const char* what) { return std::string(what) + ": " + errno_text(errno); }

timespec to_timespec(hal::Duration timeout) {
  if (timeout < hal::Duration::zero()) timeout = hal::Duration::zero();
  const auto count = timeout.count();
  return timespec{static_cast<time_t>(count / 1'000'000'000),
                  static_cast<long>(count % 1'000'000'000)};
}

}  // namespace

CanTransport::CanTransport(int fd) : fd_(fd) {
  if (fd_ >= 0) {
    const int flags = ::fcntl(fd_, F_GETFL);
    if (flags < 0 || ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK) < 0) {
      error_ = failure_text("cannot make the CAN descriptor non-blocking");
    }
  } else {
    error_ = "no CAN descriptor";
  }
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0 && error_.empty()) error_ = failure_text("eventfd");
}

CanTransport::~CanTransport() { close_all(); }

CanTransport::CanTransport(CanTransport&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      wake_fd_(std::exchange(other.wake_fd_, -1)),
      error_(std::move(other.error_)) {}

CanTransport& CanTransport::operator=(CanTransport&& other) noexcept {
  if (this != &other) {
    close_all();
    fd_ = std::exchange(other.fd_, -1);
    wake_fd_ = std::exchange(other.wake_fd_, -1);
    error_ = std::move(other.error_);
  }
  return *this;
}

void CanTransport::close_all() {
  if (fd_ >= 0) ::close(fd_);
  if (wake_fd_ >= 0) ::close(wake_fd_);
  fd_ = wake_fd_ = -1;
}

ReceiveResult CanTransport::receive(can_frame& frame, hal::Duration timeout) {
  if (fd_ < 0) {
    error_ = "no CAN descriptor";
    return ReceiveResult::failed;
  }
  std::array<pollfd, 2> fds{pollfd{wake_fd_, POLLIN, 0}, pollfd{fd_, POLLIN, 0}};
  const timespec wait = to_timespec(timeout);
  const int ready = ::ppoll(fds.data(), fds.size(), &wait, nullptr);
  if (ready < 0) {
    if (errno == EINTR) return ReceiveResult::timeout;
    error_ = failure_text("poll on the CAN descriptor");
    return ReceiveResult::failed;
  }
  if (ready == 0) return ReceiveResult::timeout;
  if (fds[0].revents & POLLIN) {
    std::uint64_t count = 0;
    // Resets the eventfd; a failure means another reader raced it, harmless.
    [[maybe_unused]] const ssize_t drained = ::read(wake_fd_, &count, sizeof count);
    return ReceiveResult::woken;
  }
  // Larger than any CAN frame, so that an oversized read shows as one.
  std::array<std::uint8_t, 128> buffer{};
  const ssize_t got = ::read(fd_, buffer.data(), buffer.size());
  if (got < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return ReceiveResult::timeout;
    error_ = failure_text("read from the CAN descriptor");
    return ReceiveResult::failed;
  }
  if (got == 0) {
    error_ = "the CAN descriptor was closed by its peer";
    return ReceiveResult::failed;
  }
  if (static_cast<std::size_t>(got) != sizeof(can_frame)) {
    error_ = "a read of " + std::to_string(got) + " bytes, not one CAN frame (" +
             std::to_string(sizeof(can_frame)) + " bytes)";
    return ReceiveResult::malformed;
  }
  std::memcpy(&frame, buffer.data(), sizeof frame);
  if (frame.len > CAN_MAX_DLEN) {
    error_ = "a CAN frame with DLC " + std::to_string(frame.len) + " (at most 8)";
    return ReceiveResult::malformed;
  }
  return ReceiveResult::frame;
}

bool CanTransport::send(const can_frame& frame) {
  if (fd_ < 0) {
    error_ = "no CAN descriptor";
    return false;
  }
  const ssize_t sent = ::write(fd_, &frame, sizeof frame);
  if (sent < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) {
      error_ = "the CAN transmit queue is full (no node acknowledging?)";
    } else {
      error_ = failure_text("write to the CAN descriptor");
    }
    return false;
  }
  if (static_cast<std::size_t>(sent) != sizeof frame) {
    error_ = "a short write to the CAN descriptor";
    return false;
  }
  return true;
}

void CanTransport::wake() {
  if (wake_fd_ < 0) return;
  const std::uint64_t one = 1;
  // A failure means the counter is full: a wake is pending already.
  [[maybe_unused]] const ssize_t written = ::write(wake_fd_, &one, sizeof one);
}

}  // namespace firetrack::drivers
