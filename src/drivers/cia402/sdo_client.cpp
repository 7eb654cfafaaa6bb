#include "firetrack/drivers/cia402/sdo_client.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <type_traits>

#include "firetrack/drivers/cia402/canopen.hpp"

namespace firetrack::drivers::canopen {

namespace {

// Command bytes (CiA 301 7.2.4.3): the command specifier is in bits 5 to 7.
constexpr std::uint8_t kUploadInitiate = 0x40;
constexpr std::uint8_t kUploadSegment = 0x60;
constexpr std::uint8_t kDownloadInitiate = 0x20;
constexpr std::uint8_t kAbort = 0x80;
constexpr std::uint8_t kExpedited = 0x02;
constexpr std::uint8_t kSizeIndicated = 0x01;
constexpr std::uint8_t kToggle = 0x10;
constexpr std::uint8_t kLastSegment = 0x01;

constexpr std::uint32_t kAbortToggle = 0x05030000;
constexpr std::uint32_t kAbortTimeout = 0x05040000;
constexpr std::uint32_t kAbortCommand = 0x05040001;
constexpr std::uint32_t kAbortMemory = 0x05040005;

int command_specifier(const can_frame& frame) { return frame.data[0] >> 5; }

std::uint32_t little_u32(const std::uint8_t* bytes) {
  return static_cast<std::uint32_t>(bytes[0]) | static_cast<std::uint32_t>(bytes[1]) << 8 |
         static_cast<std::uint32_t>(bytes[2]) << 16 | static_cast<std::uint32_t>(bytes[3]) << 24;
}

std::array<std::uint8_t, 8> initiate(std::uint8_t command, std::uint16_t index,
                                     std::uint8_t subindex) {
  return {command,
          static_cast<std::uint8_t>(index & 0xFF),
          static_cast<std::uint8_t>(index >> 8),
          subindex,
          0,
          0,
          0,
          0};
}

bool names_object(const can_frame& frame, std::uint16_t index, std::uint8_t subindex) {
  return frame.data[1] == (index & 0xFF) && frame.data[2] == (index >> 8) &&
         frame.data[3] == subindex;
}

}  // namespace

SdoClient::SdoClient(CanTransport& transport, std::uint8_t node_id, hal::Duration timeout,
                     const hal::Clock& clock, FrameHandler other_frames)
    : transport_(transport),
      node_id_(node_id),
      timeout_(timeout),
      clock_(clock),
      other_frames_(std::move(other_frames)) {}

SdoError SdoClient::error(SdoError::Kind kind, std::string_view what, std::uint16_t index,
                          std::uint8_t subindex, std::string detail,
                          std::uint32_t abort_code) const {
  char object[32];
  std::snprintf(object, sizeof object, "0x%04X:%02X", index, subindex);
  const bool upload = what == "upload";
  SdoError result;
  result.kind = kind;
  result.abort_code = abort_code;
  result.message = "SDO " + std::string(what) + " of " + object + (upload ? " from" : " to") +
                   " node " + std::to_string(node_id_) + ": " + detail;
  return result;
}

bool SdoClient::send_request(const std::array<std::uint8_t, 8>& data) {
  can_frame frame{};
  frame.can_id = sdo_request_cob_id(node_id_);
  frame.len = 8;
  std::copy(data.begin(), data.end(), frame.data);
  return transport_.send(frame);
}

void SdoClient::send_abort(std::uint16_t index, std::uint8_t subindex, std::uint32_t abort_code) {
  auto data = initiate(kAbort, index, subindex);
  for (int i = 0; i < 4; ++i) data[4 + i] = static_cast<std::uint8_t>(abort_code >> (8 * i));
  // Best effort: the transfer has failed already.
  send_request(data);
}

SdoClient::Wait SdoClient::wait_for_answer(can_frame& answer) {
  // The deadline is on the injected clock; the wait for each frame is the
  // OS's poll, bounded by what is left of it.
  const hal::Timestamp deadline = clock_.now() + timeout_;
  for (;;) {
    const hal::Duration remaining = deadline - clock_.now();
    if (remaining <= hal::Duration::zero()) return Wait::timeout;
    can_frame frame{};
    switch (transport_.receive(frame, remaining)) {
      case ReceiveResult::frame:
        if (frame.can_id == sdo_response_cob_id(node_id_)) {
          answer = frame;
          return Wait::answer;
        }
        if (other_frames_) other_frames_(frame);
        break;
      case ReceiveResult::malformed:
        ++malformed_frames_;
        break;
      case ReceiveResult::failed:
        return Wait::failed;
      case ReceiveResult::timeout:
      case ReceiveResult::woken:
        break;
    }
  }
}

SdoResult SdoClient::await_answer(std::string_view what, std::uint16_t index, std::uint8_t subindex,
                                  bool initiating, can_frame& answer) {
  using Kind = SdoError::Kind;
  for (;;) {
    switch (wait_for_answer(answer)) {
      case Wait::timeout:
        send_abort(index, subindex, kAbortTimeout);
        return error(
            Kind::timeout, what, index, subindex,
            "no answer within " + std::to_string(timeout_ / std::chrono::milliseconds(1)) + " ms");
      case Wait::failed:
        return error(Kind::transport, what, index, subindex, transport_.error());
      case Wait::answer:
        break;
    }
    if (answer.len != 8) {
      send_abort(index, subindex, kAbortCommand);
      return error(
          Kind::protocol, what, index, subindex,
          "a malformed answer of " + std::to_string(answer.len) + " bytes (SDO frames have 8)");
    }
    if (answer.data[0] == kAbort) {
      const std::uint32_t code = little_u32(answer.data + 4);
      char text[16];
      std::snprintf(text, sizeof text, "0x%08X", code);
      return error(Kind::aborted, what, index, subindex,
                   std::string("aborted by the node: ") + text + " (" +
                       std::string(sdo_abort_text(code)) + ")",
                   code);
    }
    // An initiate answer naming another object is a late answer to an
    // earlier, timed-out request: not this transfer's.
    if (!initiating || names_object(answer, index, subindex)) return std::nullopt;
  }
}

void SdoClient::pump(hal::Duration duration) {
  const hal::Timestamp until = clock_.now() + duration;
  for (hal::Duration remaining = duration; remaining > hal::Duration::zero();
       remaining = until - clock_.now()) {
    can_frame frame{};
    const ReceiveResult result = transport_.receive(frame, remaining);
    if (result == ReceiveResult::frame && other_frames_) other_frames_(frame);
    if (result == ReceiveResult::malformed) ++malformed_frames_;
    if (result == ReceiveResult::failed) return;
  }
}

Expected<std::vector<std::uint8_t>, SdoError> SdoClient::upload(std::uint16_t index,
                                                                std::uint8_t subindex) {
  using Kind = SdoError::Kind;
  auto fail = [&](Kind kind, std::string detail, std::uint32_t code = 0) {
    return unexpected(error(kind, "upload", index, subindex, std::move(detail), code));
  };
  auto answer_for = [&](bool initiating, can_frame& answer) {
    return await_answer("upload", index, subindex, initiating, answer);
  };

  if (!send_request(initiate(kUploadInitiate, index, subindex))) {
    return fail(Kind::transport, transport_.error());
  }
  can_frame answer{};
  if (auto failure = answer_for(true, answer)) return unexpected(std::move(*failure));
  if (command_specifier(answer) != 2) {
    send_abort(index, subindex, kAbortCommand);
    return fail(Kind::protocol, "unexpected command specifier " +
                                    std::to_string(command_specifier(answer)) +
                                    " in the initiate answer");
  }
  const bool size_indicated = answer.data[0] & kSizeIndicated;
  if (answer.data[0] & kExpedited) {
    const std::size_t unused = size_indicated ? (answer.data[0] >> 2) & 0x03 : 0;
    return std::vector<std::uint8_t>(answer.data + 4, answer.data + 8 - unused);
  }
  const std::size_t announced = size_indicated ? little_u32(answer.data + 4) : 0;
  if (announced > kMaxUploadBytes) {
    send_abort(index, subindex, kAbortMemory);
    return fail(Kind::protocol, "announces " + std::to_string(announced) + " bytes, more than " +
                                    std::to_string(kMaxUploadBytes) + " accepted");
  }
  std::vector<std::uint8_t> data;
  std::uint8_t toggle = 0;
  for (;;) {
    if (!send_request({static_cast<std::uint8_t>(kUploadSegment | toggle), 0, 0, 0, 0, 0, 0, 0})) {
      return fail(Kind::transport, transport_.error());
    }
    if (auto failure = answer_for(false, answer)) return unexpected(std::move(*failure));
    if (command_specifier(answer) != 0) {
      send_abort(index, subindex, kAbortCommand);
      return fail(Kind::protocol, "unexpected command specifier " +
                                      std::to_string(command_specifier(answer)) + " in a segment");
    }
    if ((answer.data[0] & kToggle) != toggle) {
      send_abort(index, subindex, kAbortToggle);
      return fail(Kind::protocol,
                  "toggle bit not alternated in segment " + std::to_string(data.size() / 7 + 1));
    }
    const std::size_t unused = (answer.data[0] >> 1) & 0x07;
    data.insert(data.end(), answer.data + 1, answer.data + 8 - unused);
    if (data.size() > kMaxUploadBytes || (size_indicated && data.size() > announced)) {
      send_abort(index, subindex, kAbortMemory);
      return fail(Kind::protocol, "sent more data than " +
                                      std::to_string(size_indicated ? announced : kMaxUploadBytes) +
                                      " bytes");
    }
    if (answer.data[0] & kLastSegment) break;
    toggle ^= kToggle;
  }
  if (size_indicated && data.size() != announced) {
    return fail(Kind::protocol, "sent " + std::to_string(data.size()) + " bytes, announced " +
                                    std::to_string(announced));
  }
  return data;
}

SdoResult SdoClient::download(std::uint16_t index, std::uint8_t subindex,
                              std::span<const std::uint8_t> data) {
  using Kind = SdoError::Kind;
  auto fail = [&](Kind kind, std::string detail, std::uint32_t code = 0) {
    return error(kind, "download", index, subindex, std::move(detail), code);
  };
  auto answer_for = [&](bool initiating, can_frame& answer) {
    return await_answer("download", index, subindex, initiating, answer);
  };

  if (data.empty()) return fail(Kind::protocol, "nothing to write");
  std::array<std::uint8_t, 8> request{};
  const bool expedited = data.size() <= 4;
  if (expedited) {
    const auto unused = static_cast<std::uint8_t>(4 - data.size());
    request =
        initiate(kDownloadInitiate | (unused << 2) | kExpedited | kSizeIndicated, index, subindex);
    std::copy(data.begin(), data.end(), request.begin() + 4);
  } else {
    request = initiate(kDownloadInitiate | kSizeIndicated, index, subindex);
    const auto size = static_cast<std::uint32_t>(data.size());
    for (int i = 0; i < 4; ++i) request[4 + i] = static_cast<std::uint8_t>(size >> (8 * i));
  }
  if (!send_request(request)) return fail(Kind::transport, transport_.error());
  can_frame answer{};
  if (auto failure = answer_for(true, answer)) return failure;
  if (command_specifier(answer) != 3) {
    send_abort(index, subindex, kAbortCommand);
    return fail(Kind::protocol, "unexpected command specifier " +
                                    std::to_string(command_specifier(answer)) +
                                    " in the initiate answer");
  }
  if (expedited) return std::nullopt;

  std::uint8_t toggle = 0;
  for (std::size_t offset = 0; offset < data.size();) {
    const std::size_t chunk = std::min<std::size_t>(7, data.size() - offset);
    const bool last = offset + chunk == data.size();
    std::array<std::uint8_t, 8> segment{};
    segment[0] = static_cast<std::uint8_t>(toggle | ((7 - chunk) << 1) | (last ? kLastSegment : 0));
    std::copy(data.begin() + static_cast<std::ptrdiff_t>(offset),
              data.begin() + static_cast<std::ptrdiff_t>(offset + chunk), segment.begin() + 1);
    if (!send_request(segment)) return fail(Kind::transport, transport_.error());
    if (auto failure = answer_for(false, answer)) return failure;
    if (command_specifier(answer) != 1) {
      send_abort(index, subindex, kAbortCommand);
      return fail(Kind::protocol, "unexpected command specifier " +
                                      std::to_string(command_specifier(answer)) +
                                      " in a segment answer");
    }
    if ((answer.data[0] & kToggle) != toggle) {
      send_abort(index, subindex, kAbortToggle);
      return fail(Kind::protocol, "toggle bit not alternated in the answer to segment " +
                                      std::to_string(offset / 7 + 1));
    }
    offset += chunk;
    toggle ^= kToggle;
  }
  return std::nullopt;
}

template <typename Integer>
Expected<Integer, SdoError> SdoClient::read(std::uint16_t index, std::uint8_t subindex) {
  auto bytes = upload(index, subindex);
  if (!bytes) return unexpected(bytes.error());
  const std::vector<std::uint8_t>& data = bytes.value();
  // An expedited answer without its size carries four bytes.
  const bool size_fits =
      data.size() == sizeof(Integer) || (data.size() == 4 && sizeof(Integer) < 4);
  if (!size_fits) {
    return unexpected(error(SdoError::Kind::protocol, "upload", index, subindex,
                            std::to_string(data.size()) + " bytes where " +
                                std::to_string(sizeof(Integer)) + " were expected"));
  }
  using Unsigned = std::make_unsigned_t<Integer>;
  Unsigned value = 0;
  for (std::size_t i = 0; i < sizeof(Integer); ++i) {
    value = static_cast<Unsigned>(value | static_cast<Unsigned>(data[i]) << (8 * i));
  }
  return static_cast<Integer>(value);
}

template <typename Integer>
SdoResult SdoClient::write(std::uint16_t index, std::uint8_t subindex, Integer value) {
  using Unsigned = std::make_unsigned_t<Integer>;
  const auto bits = static_cast<Unsigned>(value);
  std::array<std::uint8_t, sizeof(Integer)> data{};
  for (std::size_t i = 0; i < sizeof(Integer); ++i) {
    data[i] = static_cast<std::uint8_t>(bits >> (8 * i));
  }
  return download(index, subindex, data);
}

Expected<std::string, SdoError> SdoClient::read_string(std::uint16_t index, std::uint8_t subindex) {
  auto bytes = upload(index, subindex);
  if (!bytes) return unexpected(bytes.error());
  std::string text(bytes.value().begin(), bytes.value().end());
  while (!text.empty() && text.back() == '\0') text.pop_back();
  // Logged and shown as is: keep it printable.
  for (char& c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7E) c = '?';
  }
  return text;
}

template Expected<std::uint8_t, SdoError> SdoClient::read(std::uint16_t, std::uint8_t);
template Expected<std::uint16_t, SdoError> SdoClient::read(std::uint16_t, std::uint8_t);
template Expected<std::uint32_t, SdoError> SdoClient::read(std::uint16_t, std::uint8_t);
template Expected<std::int8_t, SdoError> SdoClient::read(std::uint16_t, std::uint8_t);
template Expected<std::int16_t, SdoError> SdoClient::read(std::uint16_t, std::uint8_t);
template Expected<std::int32_t, SdoError> SdoClient::read(std::uint16_t, std::uint8_t);
template SdoResult SdoClient::write(std::uint16_t, std::uint8_t, std::uint8_t);
template SdoResult SdoClient::write(std::uint16_t, std::uint8_t, std::uint16_t);
template SdoResult SdoClient::write(std::uint16_t, std::uint8_t, std::uint32_t);
template SdoResult SdoClient::write(std::uint16_t, std::uint8_t, std::int8_t);
template SdoResult SdoClient::write(std::uint16_t, std::uint8_t, std::int16_t);
template SdoResult SdoClient::write(std::uint16_t, std::uint8_t, std::int32_t);

}  // namespace firetrack::drivers::canopen
