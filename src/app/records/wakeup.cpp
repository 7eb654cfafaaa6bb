#include "wakeup.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <thread>

namespace firetrack::app::records::detail {

Wakeup::Wakeup() : fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {}

Wakeup::~Wakeup() {
  if (fd_ >= 0) ::close(fd_);
}

void Wakeup::signal() noexcept {
  if (fd_ < 0) return;
  const std::uint64_t one = 1;
  // Fails only with EAGAIN, when the counter is already near its maximum:
  // then the waiter is signalled anyway.
  [[maybe_unused]] const ssize_t written = ::write(fd_, &one, sizeof one);
}

void Wakeup::wait_for(std::chrono::nanoseconds timeout) noexcept {
  timeout = std::max(timeout, std::chrono::nanoseconds::zero());
  if (fd_ < 0) {
    // No eventfd (out of descriptors at start): poll at a short interval.
    std::this_thread::sleep_for(
        std::min<std::chrono::nanoseconds>(timeout, std::chrono::milliseconds(5)));
    return;
  }
  pollfd descriptor{fd_, POLLIN, 0};
  const auto whole_s = std::chrono::duration_cast<std::chrono::seconds>(timeout);
  const timespec limit{static_cast<time_t>(whole_s.count()),
                       static_cast<long>((timeout - whole_s).count())};
  if (::ppoll(&descriptor, 1, &limit, nullptr) > 0) {
    std::uint64_t count = 0;
    [[maybe_unused]] const ssize_t read_bytes = ::read(fd_, &count, sizeof count);
  }
}

}  // namespace firetrack::app::records::detail
