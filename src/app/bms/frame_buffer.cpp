#include "frame_buffer.hpp"

#include <cstring>

namespace firetrack::app::bms {

std::span<std::uint8_t> FrameBuffer::free_space() {
  return {bytes_.data() + end_, bytes_.size() - end_};
}

void FrameBuffer::commit(std::size_t count) { end_ += count; }

FrameBuffer::Next FrameBuffer::front(std::span<const std::uint8_t>& frame) const {
  const std::size_t available = end_ - begin_;
  const std::uint8_t* bytes = bytes_.data() + begin_;
  // Reject a bad header as soon as its bytes are here, not once the
  // (unreliable) length has arrived.
  if (available >= 4 && (bytes[2] != 0 || bytes[3] != 0)) return Next::malformed;
  if (available < 6) return Next::incomplete;
  const std::size_t length = (static_cast<std::size_t>(bytes[4]) << 8) | bytes[5];
  if (length < 2 || length + 6 > kMaxAduBytes) return Next::malformed;
  if (available < length + 6) return Next::incomplete;
  frame = {bytes, length + 6};
  return Next::frame;
}

void FrameBuffer::pop(std::size_t count) {
  begin_ += count;
  if (begin_ == end_) begin_ = end_ = 0;
}

void FrameBuffer::compact() {
  if (begin_ == 0) return;
  std::memmove(bytes_.data(), bytes_.data() + begin_, end_ - begin_);
  end_ -= begin_;
  begin_ = 0;
}

}  // namespace firetrack::app::bms
