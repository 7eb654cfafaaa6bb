#pragma once
// Memory whose end touches an inaccessible page, so that reading a single
// byte past a buffer placed there faults, even in code built without
// AddressSanitizer (OpenCV, libjpeg): the fuzz targets put the bytes a
// camera "delivered" there.

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>

namespace firetrack::fuzz {

class GuardedBytes {
 public:
  explicit GuardedBytes(std::size_t capacity) {
    const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    capacity_ = (capacity + page - 1) / page * page;
    void* mapped = ::mmap(nullptr, capacity_ + page, PROT_READ | PROT_WRITE,
                          MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapped == MAP_FAILED) std::abort();
    base_ = static_cast<std::uint8_t*>(mapped);
    if (::mprotect(base_ + capacity_, page, PROT_NONE) != 0) std::abort();
  }
  GuardedBytes(const GuardedBytes&) = delete;
  GuardedBytes& operator=(const GuardedBytes&) = delete;

  // The last `size` bytes before the guard page (at most capacity()).
  std::uint8_t* last(std::size_t size) { return base_ + capacity_ - size; }
  std::size_t capacity() const { return capacity_; }

 private:
  std::uint8_t* base_ = nullptr;
  std::size_t capacity_ = 0;
};

}  // namespace firetrack::fuzz
