#include "test_clients.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

namespace firetrack::app::bms::testing {

ModbusClient::ModbusClient(int port) {
  context_ = modbus_new_tcp("127.0.0.1", port);
  if (context_ == nullptr) return;
  modbus_set_response_timeout(context_, static_cast<std::uint32_t>(kDeadline.count()), 0);
  connected_ = modbus_connect(context_) == 0;
}

ModbusClient::~ModbusClient() {
  if (context_ == nullptr) return;
  modbus_close(context_);
  modbus_free(context_);
}

bool ModbusClient::read_holding(int address, int count, std::vector<std::uint16_t>& values) {
  values.assign(static_cast<std::size_t>(count), 0);
  const int got = modbus_read_registers(context_, address, count, values.data());
  error_ = got < 0 ? errno : 0;
  return got == count;
}

bool ModbusClient::read_input(int address, int count, std::vector<std::uint16_t>& values) {
  values.assign(static_cast<std::size_t>(count), 0);
  const int got = modbus_read_input_registers(context_, address, count, values.data());
  error_ = got < 0 ? errno : 0;
  return got == count;
}

bool ModbusClient::write_register(int address, int value) {
  const int written = modbus_write_register(context_, address, static_cast<std::uint16_t>(value));
  error_ = written < 0 ? errno : 0;
  return written == 1;
}

bool ModbusClient::write_registers(int address, const std::vector<std::uint16_t>& values) {
  const int count = static_cast<int>(values.size());
  const int written = modbus_write_registers(context_, address, count, values.data());
  error_ = written < 0 ? errno : 0;
  return written == count;
}

RawSocket::RawSocket(int port) {
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

RawSocket::~RawSocket() {
  if (fd_ >= 0) ::close(fd_);
}

bool RawSocket::send_bytes(const std::vector<std::uint8_t>& bytes,
                           std::chrono::milliseconds deadline) {
  const auto give_up = std::chrono::steady_clock::now() + deadline;
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t written =
        ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (written > 0) {
      sent += static_cast<std::size_t>(written);
      continue;
    }
    if (written < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        give_up - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd descriptor{fd_, POLLOUT, 0};
    ::poll(&descriptor, 1, static_cast<int>(left.count()));
  }
  return true;
}

std::vector<std::uint8_t> RawSocket::receive(std::size_t count,
                                             std::chrono::milliseconds deadline) {
  std::vector<std::uint8_t> bytes;
  const auto give_up = std::chrono::steady_clock::now() + deadline;
  while (bytes.size() < count) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        give_up - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd descriptor{fd_, POLLIN, 0};
    if (::poll(&descriptor, 1, static_cast<int>(left.count())) <= 0) break;
    std::uint8_t buffer[512];
    const ssize_t got = ::recv(fd_, buffer, std::min(sizeof buffer, count - bytes.size()), 0);
    if (got <= 0) break;
    bytes.insert(bytes.end(), buffer, buffer + got);
  }
  return bytes;
}

bool RawSocket::wait_closed(std::chrono::milliseconds deadline) {
  const auto give_up = std::chrono::steady_clock::now() + deadline;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        give_up - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd descriptor{fd_, POLLIN, 0};
    if (::poll(&descriptor, 1, static_cast<int>(left.count())) <= 0) return false;
    std::uint8_t buffer[4096];
    const ssize_t got = ::recv(fd_, buffer, sizeof buffer, 0);
    if (got == 0) return true;
    if (got < 0) return errno == ECONNRESET || errno == EPIPE;
  }
}

std::vector<std::uint8_t> read_request(std::uint16_t transaction, int function, int address,
                                       int count, std::uint8_t unit) {
  return {static_cast<std::uint8_t>(transaction >> 8),
          static_cast<std::uint8_t>(transaction & 0xFF),
          0,
          0,
          0,
          6,
          unit,
          static_cast<std::uint8_t>(function),
          static_cast<std::uint8_t>(address >> 8),
          static_cast<std::uint8_t>(address & 0xFF),
          static_cast<std::uint8_t>(count >> 8),
          static_cast<std::uint8_t>(count & 0xFF)};
}

}  // namespace firetrack::app::bms::testing
