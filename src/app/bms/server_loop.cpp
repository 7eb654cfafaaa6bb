#include "server_loop.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "firetrack/app/bms/register_map.hpp"
#include "request_policy.hpp"

namespace firetrack::app::bms {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kMaxPollTimeoutMs = 1000;  // the eventfd wakes it for stop(); this is only a bound
constexpr auto kAcceptPause = std::chrono::milliseconds(100);

Clock::duration seconds(double value) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(value));
}

std::string peer_name(const sockaddr_in& peer) {
  char text[INET_ADDRSTRLEN] = "?";
  inet_ntop(AF_INET, &peer.sin_addr, text, sizeof text);
  return std::string(text) + ":" + std::to_string(ntohs(peer.sin_port));
}

}  // namespace

struct ServerLoop::Client {
  int fd = -1;
  std::string name;      // address:port, for the log
  bool allowed = false;  // may command, where commands are enabled
  FrameBuffer buffer;
  Clock::time_point last_request;                  // or the connection
  std::optional<Clock::time_point> partial_since;  // a request begun, not complete
};

ServerLoop::ServerLoop(const BmsServerConfig& config, std::vector<Ipv4Network> allowed,
                       const StatusPublisher& status, BmsCommands& commands, modbus_t* context,
                       int listen_fd)
    : config_(config),
      allowed_(std::move(allowed)),
      status_(status),
      commands_(commands),
      context_(context),
      listen_fd_(listen_fd) {
  wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  // Holding registers up to the command register; input registers for the
  // status block. decide_request keeps reads out of the gap between them.
  mapping_ =
      modbus_mapping_new_start_address(0, 0, 0, 0, 0, reg::command + 1, 0, kStatusRegisterCount);
  if (wake_fd_ < 0 || mapping_ == nullptr) {
    const int error = errno;
    if (wake_fd_ >= 0) ::close(wake_fd_);
    if (mapping_ != nullptr) modbus_mapping_free(mapping_);
    throw std::runtime_error(std::string("BMS Modbus server cannot start: ") +
                             std::strerror(error));
  }
}

ServerLoop::~ServerLoop() {
  for (auto& client : clients_) {
    if (client->fd >= 0) ::close(client->fd);
  }
  ::close(listen_fd_);
  ::close(wake_fd_);
  modbus_set_socket(context_, -1);  // modbus_free does not close it; keep it from a stale fd
  modbus_free(context_);
  modbus_mapping_free(mapping_);
}

void ServerLoop::wake() {
  stop_requested_.store(true, std::memory_order_release);
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t written = ::write(wake_fd_, &one, sizeof one);
}

BmsServerCounters ServerLoop::counters() const {
  BmsServerCounters counters;
  counters.clients_connected = counters_.clients_connected.load();
  counters.connections_accepted = counters_.connections_accepted.load();
  counters.connections_refused = counters_.connections_refused.load();
  counters.requests_answered = counters_.requests_answered.load();
  counters.exceptions_sent = counters_.exceptions_sent.load();
  counters.commands_accepted = counters_.commands_accepted.load();
  counters.closed_malformed = counters_.closed_malformed.load();
  counters.closed_idle = counters_.closed_idle.load();
  counters.closed_incomplete = counters_.closed_incomplete.load();
  counters.closed_send_failed = counters_.closed_send_failed.load();
  return counters;
}

void ServerLoop::run() {
  std::vector<pollfd> fds;
  while (!stop_requested_.load(std::memory_order_acquire)) {
    const Clock::time_point before = Clock::now();
    if (accept_paused_until_ && before >= *accept_paused_until_) accept_paused_until_.reset();
    fds.clear();
    fds.push_back({wake_fd_, POLLIN, 0});
    fds.push_back({accept_paused_until_ ? -1 : listen_fd_, POLLIN, 0});  // -1: poll skips it
    for (const auto& client : clients_) fds.push_back({client->fd, POLLIN, 0});
    const int ready = ::poll(fds.data(), fds.size(), poll_timeout_ms(before));
    if (ready < 0 && errno != EINTR) {
      spdlog::error("BMS Modbus server: poll failed: {}", std::strerror(errno));
      break;
    }
    if (stop_requested_.load(std::memory_order_acquire)) break;
    const Clock::time_point now = Clock::now();
    if (ready > 0) {
      // Clients first: accepting appends to clients_, past the fds polled.
      const std::size_t polled = clients_.size();
      for (std::size_t index = 0; index < polled; ++index) {
        if (fds[index + 2].revents != 0 && clients_[index]->fd >= 0) serve(*clients_[index], now);
      }
      if ((fds[1].revents & POLLIN) != 0) accept_clients(now);
    }
    expire(now);
    std::erase_if(clients_, [](const std::unique_ptr<Client>& client) { return client->fd < 0; });
    counters_.clients_connected.store(static_cast<int>(clients_.size()));
  }
}

int ServerLoop::poll_timeout_ms(Clock::time_point now) const {
  Clock::time_point next = now + std::chrono::milliseconds(kMaxPollTimeoutMs);
  if (accept_paused_until_) next = std::min(next, *accept_paused_until_);
  for (const auto& client : clients_) {
    next = std::min(next, client->last_request + seconds(config_.idle_timeout_s));
    if (client->partial_since) {
      next = std::min(next, *client->partial_since + seconds(config_.frame_timeout_s));
    }
  }
  if (next <= now) return 0;
  // Rounded up, so that the deadline has passed when poll returns.
  const auto wait = std::chrono::ceil<std::chrono::milliseconds>(next - now);
  return static_cast<int>(std::min<std::int64_t>(wait.count(), kMaxPollTimeoutMs));
}

void ServerLoop::accept_clients(Clock::time_point now) {
  for (;;) {
    sockaddr_in peer{};
    socklen_t length = sizeof peer;
    const int fd = ::accept4(listen_fd_, reinterpret_cast<sockaddr*>(&peer), &length,
                             SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EINTR || errno == ECONNABORTED) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) {
        // Out of descriptors: the listening socket stays readable, so stop
        // polling it for a moment rather than spin.
        spdlog::warn("BMS Modbus server: cannot accept a connection: {}", std::strerror(errno));
        accept_paused_until_ = now + kAcceptPause;
      }
      return;
    }
    const std::string name = peer_name(peer);
    if (static_cast<int>(clients_.size()) >= config_.max_clients) {
      ++counters_.connections_refused;  // before the close, as in close_client
      ::close(fd);
      std::uint64_t suppressed = 0;
      if (refused_log_.allow(now, suppressed)) {
        spdlog::warn("BMS Modbus server: refused {}: already {} clients (max_clients){}", name,
                     clients_.size(),
                     suppressed > 0 ? fmt::format(", {} more refused", suppressed) : "");
      }
      continue;
    }
    const int no_delay = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &no_delay, sizeof no_delay);
    auto client = std::make_unique<Client>();
    client->fd = fd;
    client->name = name;
    client->allowed = any_contains(allowed_, ntohl(peer.sin_addr.s_addr));
    client->last_request = now;
    clients_.push_back(std::move(client));
    ++counters_.connections_accepted;
    spdlog::debug("BMS Modbus server: {} connected{}", name,
                  clients_.back()->allowed ? " (may command)" : "");
  }
}

void ServerLoop::serve(Client& client, Clock::time_point now) {
  const std::span<std::uint8_t> space = client.buffer.free_space();
  const ssize_t got = ::recv(client.fd, space.data(), space.size(), 0);
  if (got == 0) {
    close_client(client, nullptr, "closed by the client");
    return;
  }
  if (got < 0) {
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      close_client(client, nullptr, std::strerror(errno));
    }
    return;
  }
  client.buffer.commit(static_cast<std::size_t>(got));
  bool completed = false;
  std::span<const std::uint8_t> frame;
  for (;;) {
    const FrameBuffer::Next next = client.buffer.front(frame);
    if (next == FrameBuffer::Next::incomplete) break;
    if (next == FrameBuffer::Next::malformed) {
      close_client(client, &counters_.closed_malformed,
                   "sent bytes that are not Modbus TCP (protocol id not 0 or a bad length)", true);
      return;
    }
    answer(client, frame, now);
    if (client.fd < 0) return;
    client.buffer.pop(frame.size());
    completed = true;
  }
  client.buffer.compact();
  if (client.buffer.empty()) {
    client.partial_since.reset();
  } else if (completed || !client.partial_since) {
    client.partial_since = now;  // the rest began in this read
  }
}

void ServerLoop::answer(Client& client, std::span<const std::uint8_t> frame,
                        Clock::time_point now) {
  client.last_request = now;
  const RequestDecision decision =
      decide_request(frame, {config_.commands_enabled, client.allowed});
  modbus_set_socket(context_, client.fd);
  int sent = 0;
  switch (decision.action) {
    case RequestDecision::Action::close:
      close_client(client, &counters_.closed_malformed,
                   "sent a function code of 128 or more (not Modbus)", true);
      return;
    case RequestDecision::Action::exception:
      if (decision.bad_command_value) {
        last_command_ = static_cast<CommandCode>(decision.command_value);
        last_result_ = CommandResult::bad_value;
      }
      sent = modbus_reply_exception(context_, frame.data(), decision.exception_code);
      ++counters_.exceptions_sent;
      break;
    case RequestDecision::Action::reply_from_map:
      if (decision.command) {
        last_command_ = static_cast<CommandCode>(decision.command_value);
        last_result_ = CommandResult::pending;
        last_sequence_ = commands_.post(last_command_);
        ++accepted_commands_;
        ++counters_.commands_accepted;
        std::uint64_t suppressed = 0;
        if (command_log_.allow(now, suppressed)) {
          spdlog::info("BMS Modbus server: command {} from {}", decision.command_value,
                       client.name);
        }
      }
      refresh_registers();
      sent = modbus_reply(context_, frame.data(), static_cast<int>(frame.size()), mapping_);
      break;
  }
  if (sent < 0) {
    // Non-blocking: the client's receive window is full (it does not read
    // its answers) or it is gone.
    close_client(client, &counters_.closed_send_failed, "its answer could not be sent", true);
    return;
  }
  ++counters_.requests_answered;
}

void ServerLoop::refresh_registers() {
  StatusSnapshot snapshot = status_.latest();
  snapshot.commands_enabled = config_.commands_enabled;
  // A lapse is stored just after the take that delivered it: a command
  // shown delivered is asked again until it is known not to have lapsed.
  if ((last_result_ == CommandResult::pending && commands_.delivered() >= last_sequence_) ||
      last_result_ == CommandResult::delivered) {
    last_result_ = commands_.lapsed(last_sequence_, last_command_) ? CommandResult::lapsed
                                                                   : CommandResult::delivered;
  }
  snapshot.last_command = last_command_;
  snapshot.last_command_result = last_result_;
  snapshot.command_sequence = accepted_commands_;
  const StatusRegisters registers = encode_status_registers(snapshot);
  std::copy(registers.begin(), registers.end(), mapping_->tab_input_registers);
  std::copy(registers.begin(), registers.end(), mapping_->tab_registers);
  mapping_->tab_registers[reg::command] = 0;  // the command register reads as 0
}

void ServerLoop::expire(Clock::time_point now) {
  for (auto& client : clients_) {
    if (client->fd < 0) continue;
    if (now - client->last_request >= seconds(config_.idle_timeout_s)) {
      close_client(*client, &counters_.closed_idle, "idle for idle_timeout_s");
    } else if (client->partial_since &&
               now - *client->partial_since >= seconds(config_.frame_timeout_s)) {
      close_client(*client, &counters_.closed_incomplete,
                   "a request not completed within frame_timeout_s", true);
    }
  }
}

void ServerLoop::close_client(Client& client, std::atomic<std::uint64_t>* counter,
                              const char* reason, bool abortive) {
  // Counted before the close, so that whoever sees the close sees the count.
  if (counter != nullptr) ++*counter;
  if (abortive) {
    // A reset rather than an orderly close: answers still queued for a
    // client that does not read would otherwise keep the connection
    // half-closed in the kernel for minutes.
    const linger reset{1, 0};
    setsockopt(client.fd, SOL_SOCKET, SO_LINGER, &reset, sizeof reset);
  }
  ::close(client.fd);
  client.fd = -1;
  if (counter == nullptr) {
    spdlog::debug("BMS Modbus server: {} disconnected: {}", client.name, reason);
    return;
  }
  std::uint64_t suppressed = 0;
  if (closed_log_.allow(Clock::now(), suppressed)) {
    spdlog::info("BMS Modbus server: closed {}: {}{}", client.name, reason,
                 suppressed > 0 ? fmt::format(" ({} more closed for a reason)", suppressed) : "");
  }
}

}  // namespace firetrack::app::bms
