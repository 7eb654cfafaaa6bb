#include <fcntl.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include "firetrack/drivers/v4l2/v4l2_syscalls.hpp"

namespace firetrack::drivers {

namespace {

class RealV4l2Syscalls final : public V4l2Syscalls {
 public:
  int open(const char* path, int flags) override { return ::open(path, flags); }
  int close(int fd) override { return ::close(fd); }
  int ioctl(int fd, unsigned long request, void* argument) override {
    return ::ioctl(fd, request, argument);
  }
  void* mmap(void* address, std::size_t length_bytes, int protection, int flags, int fd,
             off_t offset_bytes) override {
    return ::mmap(address, length_bytes, protection, flags, fd, offset_bytes);
  }
  int munmap(void* address, std::size_t length_bytes) override {
    return ::munmap(address, length_bytes);
  }
  int poll(pollfd* fds, nfds_t count, int timeout_ms) override {
    return ::poll(fds, count, timeout_ms);
  }
};

}  // namespace

V4l2Syscalls& real_v4l2_syscalls() {
  static RealV4l2Syscalls syscalls;
  return syscalls;
}

}  // namespace firetrack::drivers
