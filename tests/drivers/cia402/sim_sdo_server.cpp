#include "sim_sdo_server.hpp"

#include <algorithm>

namespace firetrack::drivers::cia402_sim {

namespace {

std::uint32_t little_u32(const std::uint8_t* bytes) {
  return static_cast<std::uint32_t>(bytes[0]) | static_cast<std::uint32_t>(bytes[1]) << 8 |
         static_cast<std::uint32_t>(bytes[2]) << 16 | static_cast<std::uint32_t>(bytes[3]) << 24;
}

std::array<std::uint8_t, 8> with_object(std::uint8_t command, std::uint16_t index,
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

}  // namespace

std::array<std::uint8_t, 8> SdoServer::abort(std::uint32_t code) {
  state_ = State::idle;
  auto answer = with_object(0x80, index_, subindex_);
  for (int i = 0; i < 4; ++i) answer[4 + i] = static_cast<std::uint8_t>(code >> (8 * i));
  return answer;
}

std::optional<std::array<std::uint8_t, 8>> SdoServer::handle(const can_frame& request) {
  if (request.len != 8) return std::nullopt;
  const std::uint8_t* data = request.data;
  const int command = data[0] >> 5;
  const auto toggle = static_cast<std::uint8_t>(data[0] & 0x10);
  switch (command) {
    case 2: {  // initiate upload
      index_ = static_cast<std::uint16_t>(data[1] | data[2] << 8);
      subindex_ = data[3];
      buffer_.clear();
      if (const std::uint32_t code = target_.read_object(index_, subindex_, buffer_)) {
        return abort(code);
      }
      if (buffer_.size() <= 4) {
        state_ = State::idle;
        auto answer = with_object(static_cast<std::uint8_t>(0x43 | ((4 - buffer_.size()) << 2)),
                                  index_, subindex_);
        std::copy(buffer_.begin(), buffer_.end(), answer.begin() + 4);
        return answer;
      }
      state_ = State::uploading;
      offset_ = 0;
      toggle_ = 0;
      auto answer = with_object(0x41, index_, subindex_);
      const auto size = static_cast<std::uint32_t>(buffer_.size());
      for (int i = 0; i < 4; ++i) answer[4 + i] = static_cast<std::uint8_t>(size >> (8 * i));
      return answer;
    }
    case 3: {  // upload segment
      if (state_ != State::uploading) return abort(0x05040001);
      if (toggle != toggle_) return abort(0x05030000);
      const std::size_t chunk = std::min<std::size_t>(7, buffer_.size() - offset_);
      const bool last = offset_ + chunk == buffer_.size();
      std::array<std::uint8_t, 8> answer{};
      answer[0] = static_cast<std::uint8_t>(toggle_ | ((7 - chunk) << 1) | (last ? 1 : 0));
      std::copy_n(buffer_.begin() + static_cast<std::ptrdiff_t>(offset_), chunk,
                  answer.begin() + 1);
      offset_ += chunk;
      toggle_ ^= 0x10;
      if (last) state_ = State::idle;
      return answer;
    }
    case 1: {  // initiate download
      index_ = static_cast<std::uint16_t>(data[1] | data[2] << 8);
      subindex_ = data[3];
      const bool expedited = data[0] & 0x02;
      const bool size_indicated = data[0] & 0x01;
      if (expedited) {
        const std::size_t size = size_indicated ? 4 - ((data[0] >> 2) & 0x03) : 4;
        const std::vector<std::uint8_t> value(data + 4, data + 4 + size);
        if (const std::uint32_t code = target_.write_object(index_, subindex_, value)) {
          return abort(code);
        }
        state_ = State::idle;
        return with_object(0x60, index_, subindex_);
      }
      state_ = State::downloading;
      buffer_.clear();
      toggle_ = 0;
      announced_ = size_indicated ? std::optional<std::size_t>(little_u32(data + 4)) : std::nullopt;
      return with_object(0x60, index_, subindex_);
    }
    case 0: {  // download segment
      if (state_ != State::downloading) return abort(0x05040001);
      if (toggle != toggle_) return abort(0x05030000);
      const std::size_t unused = (data[0] >> 1) & 0x07;
      buffer_.insert(buffer_.end(), data + 1, data + 8 - unused);
      const std::uint8_t answered = static_cast<std::uint8_t>(0x20 | toggle_);
      toggle_ ^= 0x10;
      if (data[0] & 0x01) {
        state_ = State::idle;
        if (announced_ && *announced_ != buffer_.size()) return abort(0x06070010);
        if (const std::uint32_t code = target_.write_object(index_, subindex_, buffer_)) {
          return abort(code);
        }
      }
      return std::array<std::uint8_t, 8>{answered, 0, 0, 0, 0, 0, 0, 0};
    }
    case 4:  // abort from the client
      state_ = State::idle;
      client_aborts_.push_back(little_u32(data + 4));
      return std::nullopt;
    default:
      return abort(0x05040001);
  }
}

}  // namespace firetrack::drivers::cia402_sim
