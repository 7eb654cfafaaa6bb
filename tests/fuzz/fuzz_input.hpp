#pragma once
// A fuzz input read front to back as the values a target needs. Past the
// end every value reads as zero, so that any input, however short, is a
// whole test case and the fuzzer never has to learn a minimum length.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>

namespace firetrack::fuzz {

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : bytes_(data, size) {}

  std::uint8_t byte() { return at_ < bytes_.size() ? bytes_[at_++] : 0; }

  // Little-endian, as the seed files are written.
  std::uint16_t u16() {
    const std::uint16_t low = byte();
    return static_cast<std::uint16_t>(low | byte() << 8);
  }
  std::uint32_t u32() {
    const std::uint32_t low = u16();
    return low | static_cast<std::uint32_t>(u16()) << 16;
  }

  // An integer in [low, high] from two bytes (the ranges used are small).
  int in_range(int low, int high) { return low + u16() % (high - low + 1); }

  // At most `count` bytes: fewer where the input ends first.
  std::span<const std::uint8_t> take(std::size_t count) {
    const std::size_t taken = std::min(count, remaining());
    const std::span<const std::uint8_t> part = bytes_.subspan(at_, taken);
    at_ += taken;
    return part;
  }
  std::span<const std::uint8_t> rest() { return take(remaining()); }
  std::size_t remaining() const { return bytes_.size() - at_; }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t at_ = 0;
};

}  // namespace firetrack::fuzz
