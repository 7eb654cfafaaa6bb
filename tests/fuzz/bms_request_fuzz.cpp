// The BMS server's request handling on one client's arbitrary byte stream,
// the way ServerLoop::serve and answer run it: the bytes arrive in reads of
// a fuzzed size into FrameBuffer, each whole frame is decided by
// decide_request and answered through libmodbus on one end of a
// socketpair. Beyond crashes it checks what request_policy.hpp promises:
// a request decided reply_from_map gets libmodbus's normal answer, never
// one of its exceptions (whose path flushes and sleeps on the server's
// thread), and an exception carries the code decided.
//
// Input: byte 0, the client's rights (bit 0 commands enabled, bit 1 allowed);
// byte 1, the size of each read (0: as much as fits); then the stream.

#include <modbus/modbus.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "firetrack/app/bms/register_map.hpp"
#include "frame_buffer.hpp"
#include "fuzz_input.hpp"
#include "request_policy.hpp"

namespace {

using namespace firetrack::app::bms;

// What ServerLoop sets up once: a libmodbus server context, the register
// map of the same shape, and a socket whose far end reads the answers.
struct ModbusEndpoint {
  ModbusEndpoint() {
    context = modbus_new_tcp("127.0.0.1", MODBUS_TCP_DEFAULT_PORT);
    mapping =
        modbus_mapping_new_start_address(0, 0, 0, 0, 0, reg::command + 1, 0, kStatusRegisterCount);
    if (context == nullptr || mapping == nullptr ||
        ::socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, sockets) != 0) {
      std::abort();
    }
    modbus_set_socket(context, sockets[0]);
    const StatusRegisters registers = encode_status_registers(StatusSnapshot{});
    std::copy(registers.begin(), registers.end(), mapping->tab_input_registers);
    std::copy(registers.begin(), registers.end(), mapping->tab_registers);
  }

  // The answer the client would read (every answer fits in one read).
  std::span<const std::uint8_t> answer() {
    const ssize_t got = ::recv(sockets[1], reply.data(), reply.size(), 0);
    return {reply.data(), got > 0 ? static_cast<std::size_t>(got) : 0};
  }

  modbus_t* context = nullptr;
  modbus_mapping_t* mapping = nullptr;
  int sockets[2] = {-1, -1};
  std::array<std::uint8_t, 1024> reply{};
};

constexpr std::size_t kFunctionAt = kMbapHeaderBytes;  // in a request and in its answer

// False where the server closes the connection instead of answering.
bool answer_frame(ModbusEndpoint& endpoint, std::span<const std::uint8_t> frame,
                  const ClientRights& rights) {
  if (frame.size() <= kMbapHeaderBytes || frame.size() > kMaxAduBytes) std::abort();
  const RequestDecision decision = decide_request(frame, rights);
  switch (decision.action) {
    case RequestDecision::Action::close:
      return false;
    case RequestDecision::Action::exception: {
      if (modbus_reply_exception(endpoint.context, frame.data(), decision.exception_code) < 0) {
        std::abort();
      }
      const std::span<const std::uint8_t> sent = endpoint.answer();
      if (sent.size() != kFunctionAt + 2 || sent[kFunctionAt + 1] != decision.exception_code) {
        std::abort();
      }
      return true;
    }
    case RequestDecision::Action::reply_from_map: {
      endpoint.mapping->tab_registers[reg::command] = 0;  // as refresh_registers leaves it
      if (modbus_reply(endpoint.context, frame.data(), static_cast<int>(frame.size()),
                       endpoint.mapping) < 0) {
        std::abort();
      }
      const std::span<const std::uint8_t> sent = endpoint.answer();
      // libmodbus refusing what the policy let through: its exception path.
      if (sent.size() <= kFunctionAt || (sent[kFunctionAt] & 0x80) != 0) std::abort();
      return true;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static ModbusEndpoint endpoint;
  firetrack::fuzz::FuzzInput input(data, size);
  const std::uint8_t rights_bits = input.byte();
  const ClientRights rights{(rights_bits & 1) != 0, (rights_bits & 2) != 0};
  const std::size_t read_size = input.byte();
  std::span<const std::uint8_t> stream = input.rest();

  FrameBuffer buffer;
  while (!stream.empty()) {
    const std::span<std::uint8_t> space = buffer.free_space();
    // compact() must always leave room: a full buffer would stall the client.
    if (space.empty()) std::abort();
    const std::size_t count =
        std::min({space.size(), stream.size(), read_size == 0 ? space.size() : read_size});
    std::memcpy(space.data(), stream.data(), count);
    buffer.commit(count);
    stream = stream.subspan(count);
    std::span<const std::uint8_t> frame;
    for (;;) {
      const FrameBuffer::Next next = buffer.front(frame);
      if (next == FrameBuffer::Next::incomplete) break;
      if (next == FrameBuffer::Next::malformed) return 0;  // the server closes the connection
      if (!answer_frame(endpoint, frame, rights)) return 0;
      buffer.pop(frame.size());
    }
    buffer.compact();
  }
  return 0;
}
