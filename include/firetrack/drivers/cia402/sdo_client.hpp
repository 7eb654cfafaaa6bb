#pragma once
// SDO client (CiA 301): expedited and segmented upload and download to one
// node, each request answered within a timeout, aborts decoded to text.
// Blocking: it runs on the bus thread, and every frame that arrives while it
// waits (heartbeats, PDOs, EMCY) is handed to the caller's handler.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "firetrack/common/expected.hpp"
#include "firetrack/drivers/cia402/can_transport.hpp"
#include "firetrack/hal/clock.hpp"

namespace firetrack::drivers::canopen {

struct SdoError {
  enum class Kind {
    timeout,    // no answer within the SDO timeout
    aborted,    // the server aborted the transfer; see abort_code
    protocol,   // an answer that breaks the protocol (wrong toggle, wrong object, ...)
    transport,  // the file descriptor failed
  };
  Kind kind = Kind::timeout;
  std::uint32_t abort_code = 0;
  // Complete, for the fault record: "SDO upload of 0x1008:00 from node 3:
  // aborted by the node: 0x06020000 (object does not exist ...)".
  std::string message;
};
// nullopt: the transfer succeeded.
using SdoResult = std::optional<SdoError>;

// The CiA 301 text of an SDO abort code ("unknown abort code" otherwise).
std::string_view sdo_abort_text(std::uint32_t abort_code);

class SdoClient {
 public:
  using FrameHandler = std::function<void(const can_frame&)>;

  // `timeout` is measured on `clock`, which outlives the client.
  SdoClient(CanTransport& transport, std::uint8_t node_id, hal::Duration timeout,
            const hal::Clock& clock, FrameHandler other_frames);

  Expected<std::vector<std::uint8_t>, SdoError> upload(std::uint16_t index, std::uint8_t subindex);
  SdoResult download(std::uint16_t index, std::uint8_t subindex,
                     std::span<const std::uint8_t> data);

  // Little-endian integers of exactly their size (an expedited answer that
  // does not state its size is taken as four bytes and truncated).
  template <typename Integer>
  Expected<Integer, SdoError> read(std::uint16_t index, std::uint8_t subindex);
  template <typename Integer>
  SdoResult write(std::uint16_t index, std::uint8_t subindex, Integer value);
  // A VISIBLE_STRING, trailing NULs removed.
  Expected<std::string, SdoError> read_string(std::uint16_t index, std::uint8_t subindex);

  // Receives and hands on frames for `duration` (between polls of a value).
  void pump(hal::Duration duration);

  // Frames dropped while waiting for an answer because they were malformed.
  std::uint64_t malformed_frames() const { return malformed_frames_; }

  // Segmented uploads longer than this are refused (out of memory abort).
  static constexpr std::size_t kMaxUploadBytes = 4096;

 private:
  enum class Wait { answer, timeout, failed };
  Wait wait_for_answer(can_frame& answer);
  // The answer to this transfer, or why there is none (timeout, abort, ...).
  SdoResult await_answer(std::string_view what, std::uint16_t index, std::uint8_t subindex,
                         bool initiating, can_frame& answer);
  SdoError error(SdoError::Kind kind, std::string_view what, std::uint16_t index,
                 std::uint8_t subindex, std::string detail, std::uint32_t abort_code = 0) const;
  void send_abort(std::uint16_t index, std::uint8_t subindex, std::uint32_t abort_code);
  bool send_request(const std::array<std::uint8_t, 8>& data);

  CanTransport& transport_;
  std::uint8_t node_id_;
  hal::Duration timeout_;
  const hal::Clock& clock_;
  FrameHandler other_frames_;
  std::uint64_t malformed_frames_ = 0;
};

}  // namespace firetrack::drivers::canopen
