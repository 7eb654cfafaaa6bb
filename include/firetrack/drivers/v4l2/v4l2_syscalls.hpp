#pragma once
// The handful of system calls the V4L2 camera makes, behind an interface so
// that tests can put a fake device (one that speaks the V4L2 ioctl protocol)
// in place of the kernel. Each method behaves like the call it is named
// after: it returns -1 (MAP_FAILED for mmap) and sets errno on failure.

#include <poll.h>
#include <sys/types.h>

#include <cstddef>

namespace firetrack::drivers {

class V4l2Syscalls {
 public:
  virtual ~V4l2Syscalls() = default;
  virtual int open(const char* path, int flags) = 0;
  virtual int close(int fd) = 0;
  virtual int ioctl(int fd, unsigned long request, void* argument) = 0;
  virtual void* mmap(void* address, std::size_t length_bytes, int protection, int flags, int fd,
                     off_t offset_bytes) = 0;
  virtual int munmap(void* address, std::size_t length_bytes) = 0;
  virtual int poll(pollfd* fds, nfds_t count, int timeout_ms) = 0;
};

// The kernel's own calls; one instance shared by every camera.
V4l2Syscalls& real_v4l2_syscalls();

}  // namespace firetrack::drivers
