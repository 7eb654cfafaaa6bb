#pragma once
// A file descriptor carrying struct can_frame, one frame per read or write:
// a SocketCAN raw socket on the robot, one end of a socketpair in the tests.
// Non-blocking, so that a full transmit queue or a silent bus never stalls
// the bus thread.

#include <linux/can.h>

#include <string>

#include "firetrack/hal/clock.hpp"

namespace firetrack::drivers {

enum class ReceiveResult {
  frame,      // `frame` holds a frame with a valid DLC (error frames included)
  timeout,    // nothing arrived within the timeout
  woken,      // wake() was called since the last receive
  malformed,  // a read of the wrong size, or a DLC above 8; see error(). The link is still usable
  failed,     // the descriptor failed or the peer closed it; see error()
};

class CanTransport {
 public:
  // Takes ownership of `fd` (switched to non-blocking here).
  explicit CanTransport(int fd);
  ~CanTransport();
  CanTransport(CanTransport&& other) noexcept;
  CanTransport& operator=(CanTransport&& other) noexcept;
  CanTransport(const CanTransport&) = delete;
  CanTransport& operator=(const CanTransport&) = delete;

  // Waits at most `timeout` for one frame. A pending wake() is reported
  // before any frame, so that a command is acted on at once.
  ReceiveResult receive(can_frame& frame, hal::Duration timeout);
  // Returns false where the write failed or the queue is full; see error().
  bool send(const can_frame& frame);
  // Makes the receive() in progress, or the next one, return `woken`.
  // The only member that may be called from another thread.
  void wake();

  // Why the last receive or send was not a success.
  const std::string& error() const { return error_; }
  int fd() const { return fd_; }

 private:
  void close_all();

  int fd_ = -1;
  int wake_fd_ = -1;  // an eventfd
  std::string error_;
};

}  // namespace firetrack::drivers
