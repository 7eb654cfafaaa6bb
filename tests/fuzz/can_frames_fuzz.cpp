// Decoding what a CiA 402 drive sends, on arbitrary frames: every decoder
// the bus thread applies to a received frame (error frame, heartbeat, EMCY
// and its text, the statusword in TPDO1 and the power step it leads to),
// and the SDO client reading the same frames as a node's answers to one
// transfer. The frames wait on the far end of a socketpair, which then
// shuts its sending side, so that the client sees the end of the answers at
// once instead of waiting for its timeout.
//
// Input: byte 0, the node id; byte 1, the transfer (see run_transfer);
// index (2 bytes), subindex; a length and that many bytes to download; then
// frames of 13 bytes: can_id (4, little-endian), len, data[8].

#include <linux/can.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "firetrack/drivers/cia402/can_transport.hpp"
#include "firetrack/drivers/cia402/canopen.hpp"
#include "firetrack/drivers/cia402/power_state.hpp"
#include "firetrack/drivers/cia402/sdo_client.hpp"
#include "firetrack/hal/monotonic_clock.hpp"
#include "fuzz_input.hpp"

namespace {

using namespace firetrack::drivers;

constexpr std::size_t kFrameBytes = 13;
// A socketpair queues fewer than 280 frames one way; the client's requests
// (one per answer, plus an abort) must fit the other way too.
constexpr std::size_t kMaxFrames = 200;

volatile std::size_t sink = 0;  // keeps the decoders' results alive

void decode_every_way(const can_frame& frame) {
  if (auto report = canopen::decode_error_frame(frame)) sink = sink + report->description.size();
  if (auto state = canopen::decode_heartbeat(frame)) {
    sink = sink + canopen::nmt_state_name(*state).size();
  }
  if (auto emergency = canopen::decode_emergency(frame)) {
    sink = sink + canopen::describe(*emergency).size();
  }
  const auto statusword = static_cast<std::uint16_t>(frame.data[0] | frame.data[1] << 8);
  const cia402::PowerState state = cia402::decode_power_state(statusword);
  sink = sink + cia402::power_state_name(state).size();
  for (const bool want_enabled : {true, false}) {
    if (auto step = cia402::next_power_step(state, want_enabled)) sink = sink + step->controlword;
  }
}

can_frame frame_from(std::span<const std::uint8_t> bytes) {
  can_frame frame{};
  frame.can_id = static_cast<canid_t>(bytes[0] | bytes[1] << 8 | bytes[2] << 16 |
                                      static_cast<canid_t>(bytes[3]) << 24);
  frame.len = bytes[4];
  std::memcpy(frame.data, bytes.data() + 5, sizeof frame.data);
  return frame;
}

void run_transfer(canopen::SdoClient& client, std::uint8_t kind, std::uint16_t index,
                  std::uint8_t subindex, std::span<const std::uint8_t> download) {
  switch (kind % 9) {
    case 0:
      if (auto data = client.upload(index, subindex)) sink = sink + data.value().size();
      break;
    case 1:
      if (auto value = client.read<std::uint8_t>(index, subindex)) sink = sink + value.value();
      break;
    case 2:
      if (auto value = client.read<std::uint16_t>(index, subindex)) sink = sink + value.value();
      break;
    case 3:
      if (auto value = client.read<std::uint32_t>(index, subindex)) sink = sink + value.value();
      break;
    case 4:
      if (auto value = client.read<std::int16_t>(index, subindex)) sink = sink + value.value();
      break;
    case 5:
      if (auto value = client.read<std::int32_t>(index, subindex)) sink = sink + value.value();
      break;
    case 6:
      if (auto text = client.read_string(index, subindex)) sink = sink + text.value().size();
      break;
    case 7:
      if (auto failure = client.download(index, subindex, download)) {
        sink = sink + failure->message.size();
      }
      break;
    case 8:
      client.pump(std::chrono::seconds(1));  // ends at the end of the frames
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  firetrack::fuzz::FuzzInput input(data, size);
  const auto node = static_cast<std::uint8_t>(1 + input.byte() % 127);
  const std::uint8_t kind = input.byte();
  const std::uint16_t index = input.u16();
  const std::uint8_t subindex = input.byte();
  const std::span<const std::uint8_t> download = input.take(input.byte() % 33);
  std::vector<can_frame> frames;
  while (input.remaining() >= kFrameBytes && frames.size() < kMaxFrames) {
    frames.push_back(frame_from(input.take(kFrameBytes)));
  }

  for (const can_frame& frame : frames) {
    // The transport hands on only frames of a valid DLC.
    if (frame.len <= CAN_MAX_DLEN) decode_every_way(frame);
  }

  int sockets[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, sockets) != 0) std::abort();
  for (const can_frame& frame : frames) {
    if (::send(sockets[1], &frame, sizeof frame, MSG_NOSIGNAL) != sizeof frame) std::abort();
  }
  ::shutdown(sockets[1], SHUT_WR);
  {
    CanTransport transport(sockets[0]);
    const firetrack::hal::MonotonicClock clock;
    canopen::SdoClient client(transport, node, std::chrono::seconds(1), clock,
                              [](const can_frame& frame) { sink = sink + frame.len; });
    run_transfer(client, kind, index, subindex, download);
  }
  ::close(sockets[1]);
  return 0;
}
