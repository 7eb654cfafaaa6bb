#include "firetrack/app/bms/bms_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "server_loop.hpp"

namespace firetrack::app::bms {
namespace {

std::vector<Ipv4Network> parse_allowed(const BmsServerConfig& config) {
  in_addr address{};
  if (inet_pton(AF_INET, config.address.c_str(), &address) != 1) {
    throw std::invalid_argument("BMS Modbus server: address \"" + config.address +
                                "\" is not an IPv4 address");
  }
  if (config.port < 0 || config.port > 65535 || config.max_clients < 1 ||
      !(config.idle_timeout_s > 0.0) || !(config.frame_timeout_s > 0.0)) {
    throw std::invalid_argument(
        "BMS Modbus server: port, max_clients or a timeout is out of range");
  }
  std::vector<Ipv4Network> networks;
  for (const std::string& text : config.allowed_clients) {
    const std::optional<Ipv4Network> network = parse_ipv4_network(text);
    if (!network) {
      throw std::invalid_argument("BMS Modbus server: allowed client \"" + text +
                                  "\" is not an IPv4 address or network");
    }
    networks.push_back(*network);
  }
  return networks;
}

}  // namespace

struct BmsServer::Impl {
  BmsServerConfig config;
  std::vector<Ipv4Network> allowed;
  const StatusPublisher& status;
  BmsCommands& commands;
  std::unique_ptr<ServerLoop> loop;
  std::thread thread;
  int port = 0;
  bool started = false;
  BmsServerCounters final_counters;  // kept from the loop when it stops
};

BmsServer::BmsServer(BmsServerConfig config, const StatusPublisher& status, BmsCommands& commands)
    : impl_(new Impl{config, parse_allowed(config), status, commands, nullptr, {}, 0, false, {}}) {}

BmsServer::~BmsServer() { stop(); }

void BmsServer::start() {
  if (impl_->started) throw std::logic_error("BMS Modbus server: started twice");
  const BmsServerConfig& config = impl_->config;
  const std::string where = config.address + ":" + std::to_string(config.port);
  modbus_t* context = modbus_new_tcp(config.address.c_str(), config.port);
  if (context == nullptr) {
    throw std::runtime_error("BMS Modbus server cannot listen on " + where + ": " +
                             modbus_strerror(errno));
  }
  // The backlog holds connections the thread has not accepted yet; those
  // beyond max_clients are accepted and closed at once.
  const int listen_fd = modbus_tcp_listen(context, config.max_clients + 4);
  if (listen_fd < 0) {
    const int error = errno;
    modbus_free(context);
    throw std::runtime_error("BMS Modbus server cannot listen on " + where + ": " +
                             std::strerror(error));
  }
  fcntl(listen_fd, F_SETFL, fcntl(listen_fd, F_GETFL) | O_NONBLOCK);
  fcntl(listen_fd, F_SETFD, FD_CLOEXEC);
  sockaddr_in bound{};
  socklen_t length = sizeof bound;
  getsockname(listen_fd, reinterpret_cast<sockaddr*>(&bound), &length);
  impl_->port = ntohs(bound.sin_port);
  try {
    impl_->loop = std::make_unique<ServerLoop>(config, impl_->allowed, impl_->status,
                                               impl_->commands, context, listen_fd);
  } catch (...) {
    ::close(listen_fd);
    modbus_free(context);
    throw;
  }
  impl_->thread = std::thread([loop = impl_->loop.get()] { loop->run(); });
  impl_->started = true;
  spdlog::info("BMS Modbus server listening on {}:{} ({})", config.address, impl_->port,
               config.commands_enabled ? "commands enabled" : "read-only");
}

void BmsServer::stop() {
  if (!impl_->loop) return;
  impl_->loop->wake();
  if (impl_->thread.joinable()) impl_->thread.join();
  impl_->final_counters = impl_->loop->counters();
  impl_->final_counters.clients_connected = 0;  // the loop closed them
  impl_->loop.reset();
}

bool BmsServer::running() const { return impl_->loop != nullptr; }

int BmsServer::port() const { return impl_->port; }

BmsServerCounters BmsServer::counters() const {
  return impl_->loop ? impl_->loop->counters() : impl_->final_counters;
}

}  // namespace firetrack::app::bms
