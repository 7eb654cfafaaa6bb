// Cutting a byte stream into Modbus TCP frames: whole frames, frames split
// across reads, several in one read, and headers that cannot be Modbus TCP.

#include "frame_buffer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <vector>

namespace firetrack::app::bms {
namespace {

using Next = FrameBuffer::Next;

const std::vector<std::uint8_t> kRead = {0, 1, 0, 0, 0, 6, 1, 3, 0, 0, 0, 2};

void feed(FrameBuffer& buffer, const std::vector<std::uint8_t>& bytes) {
  const auto space = buffer.free_space();
  ASSERT_GE(space.size(), bytes.size());
  std::copy(bytes.begin(), bytes.end(), space.begin());
  buffer.commit(bytes.size());
}

TEST(FrameBuffer, AFrameArrivingInPieces) {
  FrameBuffer buffer;
  std::span<const std::uint8_t> frame;
  EXPECT_EQ(buffer.front(frame), Next::incomplete);
  feed(buffer, {kRead.begin(), kRead.begin() + 5});
  EXPECT_EQ(buffer.front(frame), Next::incomplete);
  feed(buffer, {kRead.begin() + 5, kRead.end() - 1});
  EXPECT_EQ(buffer.front(frame), Next::incomplete);
  feed(buffer, {kRead.back()});
  ASSERT_EQ(buffer.front(frame), Next::frame);
  EXPECT_TRUE(std::equal(frame.begin(), frame.end(), kRead.begin(), kRead.end()));
  buffer.pop(frame.size());
  EXPECT_TRUE(buffer.empty());
}

TEST(FrameBuffer, SeveralFramesInOneRead) {
  FrameBuffer buffer;
  std::vector<std::uint8_t> bytes = kRead;
  bytes.insert(bytes.end(), kRead.begin(), kRead.end());
  bytes.insert(bytes.end(), kRead.begin(), kRead.begin() + 3);
  feed(buffer, bytes);
  std::span<const std::uint8_t> frame;
  int frames = 0;
  while (buffer.front(frame) == Next::frame) {
    buffer.pop(frame.size());
    ++frames;
  }
  EXPECT_EQ(frames, 2);
  EXPECT_FALSE(buffer.empty());
  buffer.compact();
  feed(buffer, {kRead.begin() + 3, kRead.end()});
  EXPECT_EQ(buffer.front(frame), Next::frame);
}

TEST(FrameBuffer, HeadersThatAreNotModbusTcp) {
  std::span<const std::uint8_t> frame;
  FrameBuffer protocol;
  feed(protocol, {0, 1, 0, 7});  // protocol id 7: known bad before the length arrives
  EXPECT_EQ(protocol.front(frame), Next::malformed);
  FrameBuffer text;
  const char* http = "GET / HTTP/1.1\r\n";
  feed(text, std::vector<std::uint8_t>(http, http + std::strlen(http)));
  EXPECT_EQ(text.front(frame), Next::malformed);
  FrameBuffer too_short;
  feed(too_short, {0, 1, 0, 0, 0, 1, 1});  // length 1: a unit id and no function
  EXPECT_EQ(too_short.front(frame), Next::malformed);
  FrameBuffer too_long;
  feed(too_long, {0, 1, 0, 0, 0, 255});  // more than 260 bytes in all
  EXPECT_EQ(too_long.front(frame), Next::malformed);
}

}  // namespace
}  // namespace firetrack::app::bms
