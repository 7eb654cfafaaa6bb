#pragma once
// The SDO server of the simulated drive (CiA 301): expedited and segmented
// upload and download, toggle checking, aborts. It answers one request
// frame at a time; the drive decides what reading and writing mean.

#include <linux/can.h>

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace firetrack::drivers::cia402_sim {

class SdoTarget {
 public:
  virtual ~SdoTarget() = default;
  // Return 0, or the abort code.
  virtual std::uint32_t read_object(std::uint16_t index, std::uint8_t subindex,
                                    std::vector<std::uint8_t>& value) = 0;
  virtual std::uint32_t write_object(std::uint16_t index, std::uint8_t subindex,
                                     const std::vector<std::uint8_t>& value) = 0;
};

class SdoServer {
 public:
  explicit SdoServer(SdoTarget& target) : target_(target) {}
  // The answer to one request (the 8 data bytes); nullopt where none is
  // due (a client's abort, a frame of the wrong length).
  std::optional<std::array<std::uint8_t, 8>> handle(const can_frame& request);
  // Abort frames received from the client.
  const std::vector<std::uint32_t>& client_aborts() const { return client_aborts_; }

 private:
  enum class State { idle, uploading, downloading };
  std::array<std::uint8_t, 8> abort(std::uint32_t code);

  SdoTarget& target_;
  State state_ = State::idle;
  std::uint16_t index_ = 0;
  std::uint8_t subindex_ = 0;
  std::vector<std::uint8_t> buffer_;
  std::size_t offset_ = 0;
  std::optional<std::size_t> announced_;
  std::uint8_t toggle_ = 0;
  std::vector<std::uint32_t> client_aborts_;
};

}  // namespace firetrack::drivers::cia402_sim
