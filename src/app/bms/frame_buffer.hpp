#pragma once
// One client's bytes as they arrive, cut into Modbus TCP frames (ADUs) by
// the MBAP header's length field. A header that cannot be Modbus TCP
// (protocol id not 0, a length outside 2..254) means the stream cannot be
// resynchronised, so the caller closes the connection.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace firetrack::app::bms {

inline constexpr std::size_t kMbapHeaderBytes = 7;  // transaction, protocol, length, unit
inline constexpr std::size_t kMaxAduBytes = 260;    // 6 + a length of at most 254

class FrameBuffer {
 public:
  enum class Next { frame, incomplete, malformed };

  // Where the next read may put its bytes; commit() what it got.
  std::span<std::uint8_t> free_space();
  void commit(std::size_t count);

  // The complete frame at the front, if there is one; it stays valid until
  // pop().
  Next front(std::span<const std::uint8_t>& frame) const;
  void pop(std::size_t count);
  // Moves what is left to the start, making room for the next read.
  void compact();

  bool empty() const { return begin_ == end_; }

 private:
  // Room for many requests per read, so that a client sending fast is
  // served in few poll rounds; at least one whole frame always fits.
  std::array<std::uint8_t, 4096> bytes_{};
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
};

}  // namespace firetrack::app::bms
