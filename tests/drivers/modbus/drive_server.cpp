#include "drive_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace firetrack::drivers::testing {
namespace {

// CRC-16/MODBUS, computed here apart from libmodbus's, to check requests.
std::uint16_t crc16_modbus(const std::uint8_t* bytes, std::size_t length) {
  std::uint16_t crc = 0xFFFF;
  for (std::size_t index = 0; index < length; ++index) {
    crc ^= bytes[index];
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 1U) != 0 ? static_cast<std::uint16_t>((crc >> 1) ^ 0xA001U)
                            : static_cast<std::uint16_t>(crc >> 1);
    }
  }
  return crc;
}

void set_non_blocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK); }

}  // namespace

std::unique_ptr<DriveServer> DriveServer::rtu(int serial_fd) {
  return std::unique_ptr<DriveServer>(new DriveServer(Framing::rtu, serial_fd));
}

std::unique_ptr<DriveServer> DriveServer::tcp() {
  return std::unique_ptr<DriveServer>(new DriveServer(Framing::tcp, -1));
}

DriveServer::DriveServer(Framing framing, int serial_fd)
    : framing_(framing), serial_fd_(serial_fd) {
  if (socketpair(AF_UNIX, SOCK_STREAM, 0, capture_fds_) != 0) {
    throw std::runtime_error(std::string("socketpair: ") + strerror(errno));
  }
  set_non_blocking(capture_fds_[1]);
  if (framing == Framing::rtu) {
    reply_context_ = modbus_new_rtu("/dev/null", 115200, 'N', 8, 1);
  } else {
    reply_context_ = modbus_new_tcp("127.0.0.1", 0);  // port 0: the kernel picks a free one
    listen_fd_ = reply_context_ != nullptr ? modbus_tcp_listen(reply_context_, 1) : -1;
    if (listen_fd_ < 0)
      throw std::runtime_error(std::string("modbus_tcp_listen: ") + strerror(errno));
    sockaddr_in address{};
    socklen_t length = sizeof address;
    getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&address), &length);
    port_ = ntohs(address.sin_port);
  }
  if (reply_context_ == nullptr) throw std::runtime_error("libmodbus refused the server context");
  modbus_set_socket(reply_context_, capture_fds_[0]);
}

DriveServer::~DriveServer() {
  stop();
  close_client();
  if (listen_fd_ >= 0) ::close(listen_fd_);
  modbus_free(reply_context_);
  ::close(capture_fds_[0]);
  ::close(capture_fds_[1]);
}

void DriveServer::add_drive(int unit_id, DriveSimulator& drive) { drives_[unit_id] = &drive; }

void DriveServer::start() {
  thread_ = std::thread([this] { run(); });
}

void DriveServer::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void DriveServer::set_silent(bool silent) {
  std::lock_guard lock(mutex_);
  silent_ = silent;
}

void DriveServer::silence_unit(int unit_id, bool silent) {
  std::lock_guard lock(mutex_);
  if (silent) {
    silent_units_.insert(unit_id);
  } else {
    silent_units_.erase(unit_id);
  }
}

void DriveServer::answer_with_exception(int exception_code, int count) {
  std::lock_guard lock(mutex_);
  exception_code_ = exception_code;
  exceptions_left_ = count;
}

void DriveServer::corrupt_crc(int count) {
  std::lock_guard lock(mutex_);
  crc_damage_left_ = count;
}

void DriveServer::send_garbage(int count) {
  std::lock_guard lock(mutex_);
  garbage_left_ = count;
}

void DriveServer::hold_answers() {
  std::lock_guard lock(mutex_);
  hold_ = true;
}

bool DriveServer::wait_until_held() {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, std::chrono::seconds(5), [this] { return held_; });
}

void DriveServer::release() {
  {
    std::lock_guard lock(mutex_);
    hold_ = false;
  }
  changed_.notify_all();
}

void DriveServer::drop_connection() {
  std::lock_guard lock(mutex_);
  drop_requested_ = true;
}

std::uint64_t DriveServer::requests_for(int unit_id) const {
  std::lock_guard lock(mutex_);
  const auto found = requests_by_unit_.find(unit_id);
  return found == requests_by_unit_.end() ? 0 : found->second;
}

void DriveServer::close_client() {
  if (client_fd_ >= 0) ::close(client_fd_);
  client_fd_ = -1;
  if (framing_ == Framing::tcp) input_.clear();
}

void DriveServer::run() {
  for (;;) {
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
      if (drop_requested_) {
        close_client();
        drop_requested_ = false;
      }
    }
    pollfd fds[2];
    nfds_t count = 0;
    const int data_fd = framing_ == Framing::rtu ? serial_fd_ : client_fd_;
    if (data_fd >= 0) fds[count++] = {data_fd, POLLIN, 0};
    if (listen_fd_ >= 0) fds[count++] = {listen_fd_, POLLIN, 0};
    ::poll(fds, count, 5);
    for (auto& [unit, drive] : drives_) drive->advance();
    for (nfds_t index = 0; index < count; ++index) {
      if (fds[index].revents == 0) continue;
      if (fds[index].fd == listen_fd_) {
        const int accepted = ::accept(listen_fd_, nullptr, nullptr);
        if (accepted >= 0) {
          close_client();  // one client at a time: the newest
          const int no_delay = 1;
          setsockopt(accepted, IPPROTO_TCP, TCP_NODELAY, &no_delay, sizeof no_delay);
          client_fd_ = accepted;
        }
      } else {
        read_input(fds[index].fd);
      }
    }
    std::vector<std::uint8_t> frame;
    while (take_frame(frame)) handle(frame);
  }
}

void DriveServer::read_input(int fd) {
  std::uint8_t buffer[512];
  const ssize_t got = ::read(fd, buffer, sizeof buffer);
  if (got > 0) {
    input_.insert(input_.end(), buffer, buffer + got);
  } else if (framing_ == Framing::tcp && (got == 0 || errno != EAGAIN)) {
    close_client();
  }
}

bool DriveServer::take_frame(std::vector<std::uint8_t>& frame) {
  for (;;) {
    std::size_t needed = 0;
    if (framing_ == Framing::tcp) {
      if (input_.size() < 7) return false;
      const std::size_t length = (input_[4] << 8) | input_[5];
      if (length < 2 || length > 254) {
        input_.clear();
        return false;
      }
      needed = 6 + length;
    } else {
      if (input_.size() < 2) return false;
      const int function = input_[1];
      if (function == MODBUS_FC_READ_HOLDING_REGISTERS ||
          function == MODBUS_FC_READ_INPUT_REGISTERS ||
          function == MODBUS_FC_WRITE_SINGLE_REGISTER) {
        needed = 8;
      } else if (function == MODBUS_FC_WRITE_MULTIPLE_REGISTERS) {
        if (input_.size() < 7) return false;
        needed = 9 + input_[6];
      } else {
        input_.clear();  // not a request these drives know: resynchronise
        return false;
      }
    }
    if (input_.size() < needed) return false;
    frame.assign(input_.begin(), input_.begin() + static_cast<std::ptrdiff_t>(needed));
    input_.erase(input_.begin(), input_.begin() + static_cast<std::ptrdiff_t>(needed));
    if (framing_ == Framing::tcp) return true;
    const std::uint16_t crc = crc16_modbus(frame.data(), needed - 2);
    if (frame[needed - 2] == (crc & 0xFF) && frame[needed - 1] == (crc >> 8)) return true;
    // A damaged request is ignored, as a drive would.
  }
}

void DriveServer::handle(const std::vector<std::uint8_t>& frame) {
  ++requests_seen_;
  const std::size_t offset = framing_ == Framing::rtu ? 1 : 7;
  const int unit = frame[offset - 1];
  bool exception = false;
  bool damage_crc = false;
  bool garbage = false;
  int exception_code = 0;
  {
    std::unique_lock lock(mutex_);
    ++requests_by_unit_[unit];
    if (drives_.find(unit) == drives_.end() || silent_ || silent_units_.contains(unit)) return;
    if (hold_) {
      held_ = true;
      changed_.notify_all();
      changed_.wait(lock, [this] { return !hold_ || stopping_; });
      held_ = false;
      if (stopping_) return;
    }
    if (exceptions_left_ > 0) {
      --exceptions_left_;
      exception = true;
      exception_code = exception_code_;
    }
    if (crc_damage_left_ > 0) {
      --crc_damage_left_;
      damage_crc = true;
    }
    if (garbage_left_ > 0) {
      --garbage_left_;
      garbage = true;
    }
  }
  DriveSimulator& drive = *drives_[unit];
  const int function = frame[offset];
  const int address = (frame[offset + 1] << 8) | frame[offset + 2];
  const int count = (frame[offset + 3] << 8) | frame[offset + 4];
  if (exception) {
    modbus_reply_exception(reply_context_, frame.data(), static_cast<unsigned>(exception_code));
  } else {
    drive.serve(
        [&](modbus_mapping_t* mapping) {
          return modbus_reply(reply_context_, frame.data(), static_cast<int>(frame.size()),
                              mapping);
        },
        function, address, count);
  }
  std::vector<std::uint8_t> answer = collect_answer();
  if (garbage) {
    answer = {0xFF, 0x13, 0x37, 0xAB, 0x00, 0x42, 0x99, 0x5A};
  } else if (damage_crc && !answer.empty()) {
    answer.back() ^= 0xFF;
  }
  const int out_fd = framing_ == Framing::rtu ? serial_fd_ : client_fd_;
  if (out_fd >= 0 && !answer.empty()) {
    [[maybe_unused]] const ssize_t written = ::write(out_fd, answer.data(), answer.size());
  }
}

std::vector<std::uint8_t> DriveServer::collect_answer() {
  // libmodbus wrote its answer into the socket pair; collect it.
  std::vector<std::uint8_t> answer;
  std::uint8_t buffer[512];
  for (;;) {
    const ssize_t got = ::read(capture_fds_[1], buffer, sizeof buffer);
    if (got <= 0) break;
    answer.insert(answer.end(), buffer, buffer + got);
  }
  return answer;
}

}  // namespace firetrack::drivers::testing
