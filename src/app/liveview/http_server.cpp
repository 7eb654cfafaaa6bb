#include "http_server.hpp"

#include <spdlog/spdlog.h>
#include <sys/socket.h>

#include <stdexcept>
#include <string>

#include "access_token.hpp"
#include "loopback_host.hpp"
#include "page.hpp"

namespace firetrack::app::liveview {
namespace {

using namespace std::chrono_literals;

constexpr const char* kBoundary = "firetrackframe";
// How long a stream waits for the next frame before it looks whether the
// server is stopping: bounds the time a stop takes.
constexpr std::chrono::milliseconds kStreamPoll{100};
// Socket timeouts: a client that sends nothing, or reads nothing, for this
// long is dropped. They bound how long a stop can wait for a connection.
constexpr time_t kSocketTimeoutS = 1;
// Threads beyond the streams: the page, status.json and the 503s.
constexpr int kSpareThreads = 3;

void refuse(httplib::Response& response, int status, const std::string& message) {
  response.status = status;
  response.set_content(message + "\n", "text/plain; charset=utf-8");
}

}  // namespace

HttpServer::HttpServer(const LiveViewConfig& config, LatestView& latest, StreamClients& clients,
                       const LiveViewCounters& counters)
    : config_(config), latest_(latest), clients_(clients), counters_(counters) {
  const std::size_t threads = static_cast<std::size_t>(config_.max_clients + kSpareThreads);
  server_.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  // One request per connection: no idle keep-alive connection holds a
  // thread, or a stop, for longer than the socket timeout.
  server_.set_keep_alive_max_count(1);
  server_.set_keep_alive_timeout(kSocketTimeoutS);
  server_.set_read_timeout(kSocketTimeoutS, 0);
  server_.set_write_timeout(kSocketTimeoutS, 0);
  // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, with which a
  // second daemon would share the port (the kernel sharing connections
  // between the two) instead of being told it is in use.
  server_.set_socket_options([](socket_t socket) {
    const int yes = 1;
    setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  server_.set_default_headers({{"Cache-Control", "no-store"},
                               {"X-Content-Type-Options", "nosniff"},
                               {"Referrer-Policy", "no-referrer"},
                               {"X-Frame-Options", "DENY"}});
  add_routes();
}

HttpServer::~HttpServer() {
  stop(std::chrono::steady_clock::now());
  if (thread_.joinable()) thread_.join();
}

bool HttpServer::authorised(const httplib::Request& request) const {
  if (config_.token.empty()) return true;
  if (request.has_param("token") && same_token(request.get_param_value("token"), config_.token)) {
    return true;
  }
  if (request.has_header("Authorization")) {
    const std::string header = request.get_header_value("Authorization");
    if (const auto token = bearer_token(header); token && same_token(*token, config_.token)) {
      return true;
    }
  }
  return false;
}

void HttpServer::add_routes() {
  // Before any routing or reading of a body: the token (or, without one,
  // a loopback Host), then the method.
  server_.set_pre_routing_handler(
      [this](const httplib::Request& request, httplib::Response& response) {
        if (!authorised(request)) {
          response.set_header("WWW-Authenticate", "Bearer realm=\"firetrack live view\"");
          refuse(response, 401,
                 "401 a token is required: add ?token=... to the address, or send "
                 "\"Authorization: Bearer ...\"");
          return httplib::Server::HandlerResponse::Handled;
        }
        if (config_.token.empty() && request.has_header("Host") &&
            !is_loopback_host(request.get_header_value("Host"))) {
          refuse(response, 403,
                 "403 without a token the live view answers only to 127.0.0.1, [::1] or localhost");
          return httplib::Server::HandlerResponse::Handled;
        }
        if (request.method != "GET" && request.method != "HEAD") {
          response.set_header("Allow", "GET, HEAD");
          refuse(response, 405, "405 the live view is read-only: GET only");
          return httplib::Server::HandlerResponse::Handled;
        }
        return httplib::Server::HandlerResponse::Unhandled;
      });
  server_.set_error_handler([](const httplib::Request&, httplib::Response& response) {
    if (response.body.empty() && response.status == 404) {
      refuse(response, 404, "404 not found: the live view serves /, /stream.mjpg and /status.json");
    }
  });
  server_.Get("/", [](const httplib::Request&, httplib::Response& response) {
    response.set_header("Content-Security-Policy",
                        "default-src 'none'; img-src 'self'; connect-src 'self'; "
                        "script-src 'unsafe-inline'; style-src 'unsafe-inline'; "
                        "base-uri 'none'; form-action 'none'; frame-ancestors 'none'");
    const std::string_view page = page_html();
    response.set_content(page.data(), page.size(), "text/html; charset=utf-8");
  });
  server_.Get("/status.json", [this](const httplib::Request&, httplib::Response& response) {
    serve_status(response);
  });
  server_.Get("/stream.mjpg", [this](const httplib::Request& request, httplib::Response& response) {
    serve_stream(request, response);
  });
}

void HttpServer::serve_status(httplib::Response& response) const {
  const std::shared_ptr<const nlohmann::json> latest = latest_.status();
  nlohmann::json status = latest ? *latest : nlohmann::json{{"state", nullptr}};
  status["liveview"] = {
      {"frames_encoded", counters_.frames_encoded.load(std::memory_order_relaxed)},
      {"frames_dropped", counters_.frames_dropped.load(std::memory_order_relaxed)},
      {"copies_posted", counters_.copies_posted.load(std::memory_order_relaxed)},
      {"stream_clients", clients_.count()},
      {"max_clients", clients_.max_clients()},
      {"stream_fps", config_.stream_fps},
      {"clients", clients_.describe()}};
  response.set_content(status.dump(), "application/json");
}

void HttpServer::serve_stream(const httplib::Request& request, httplib::Response& response) {
  std::shared_ptr<StreamClient> client =
      clients_.try_add(request.remote_addr + ":" + std::to_string(request.remote_port));
  if (!client) {
    response.set_header("Retry-After", "5");
    refuse(response, 503,
           "503 the live view serves " + std::to_string(clients_.max_clients()) +
               " stream(s) at once ([liveview] max_clients); try again later");
    return;
  }
  // Each call sends the newest frame, if there is a newer one than the
  // last sent: a slow client misses frames, and nothing is queued for it
  // beyond the socket's own buffer.
  response.set_content_provider(
      std::string("multipart/x-mixed-replace; boundary=") + kBoundary,
      [this, client, sent = std::uint64_t{0}](std::size_t, httplib::DataSink& sink) mutable {
        const std::shared_ptr<const EncodedFrame> frame = latest_.frame_after(sent, kStreamPoll);
        if (latest_.stopped()) return false;
        if (!frame) return true;  // nothing new yet
        sent = frame->number;
        const std::string header = std::string("--") + kBoundary +
                                   "\r\nContent-Type: image/jpeg\r\nContent-Length: " +
                                   std::to_string(frame->jpeg.size()) + "\r\n\r\n";
        if (!sink.write(header.data(), header.size()) ||
            !sink.write(reinterpret_cast<const char*>(frame->jpeg.data()), frame->jpeg.size()) ||
            !sink.write("\r\n", 2)) {
          return false;
        }
        client->frames_sent.fetch_add(1, std::memory_order_relaxed);
        return true;
      },
      [this, client](bool) { clients_.remove(client); });
}

void HttpServer::start() {
  if (config_.port == 0) {
    port_ = server_.bind_to_any_port(config_.address);
    if (port_ <= 0) {
      throw std::runtime_error("cannot listen on " + config_.address + " (any port)");
    }
  } else {
    if (!server_.bind_to_port(config_.address, config_.port)) {
      throw std::runtime_error("cannot listen on " + config_.address + " port " +
                               std::to_string(config_.port) + " (in use, or not this machine's)");
    }
    port_ = config_.port;
  }
  thread_ = std::thread([this] {
    if (!server_.listen_after_bind()) spdlog::error("live view: the server stopped on an error");
    std::lock_guard<std::mutex> lock(finished_mutex_);
    finished_ = true;
    finished_changed_.notify_all();
  });
  // stop() does nothing before the server runs: wait until it does.
  const auto until = std::chrono::steady_clock::now() + 2s;
  while (!server_.is_running() && std::chrono::steady_clock::now() < until) {
    std::unique_lock<std::mutex> lock(finished_mutex_);
    if (finished_) break;
    finished_changed_.wait_for(lock, 1ms);
  }
}

bool HttpServer::stop(std::chrono::steady_clock::time_point deadline) {
  if (!thread_.joinable()) return true;
  if (!stop_requested_) {
    // Once only: httplib's stop() must not be called again while its
    // listening thread is still finishing.
    stop_requested_ = true;
    latest_.stop();
    server_.stop();
  }
  std::unique_lock<std::mutex> lock(finished_mutex_);
  if (!finished_changed_.wait_until(lock, deadline, [this] { return finished_; })) return false;
  lock.unlock();
  thread_.join();
  return true;
}

}  // namespace firetrack::app::liveview
