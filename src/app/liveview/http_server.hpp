#pragma once
// The live view's HTTP side (cpp-httplib): GET / (the page), GET
// /stream.mjpg (MJPEG, at most max_clients at once) and GET /status.json;
// every other method is refused with 405, every other path with 404, and
// where a token is configured a request without it gets 401. It can
// change nothing. One thread accepts; a small pool serves.

#include <httplib.h>

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "counters.hpp"
#include "firetrack/app/liveview/liveview_config.hpp"
#include "latest_view.hpp"
#include "stream_clients.hpp"

namespace firetrack::app::liveview {

class HttpServer {
 public:
  HttpServer(const LiveViewConfig& config, LatestView& latest, StreamClients& clients,
             const LiveViewCounters& counters);
  ~HttpServer();  // stops, waiting for the last connection
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds and starts serving; throws std::runtime_error where it cannot
  // listen (the port in use, an address not on this machine).
  void start();
  int port() const { return port_; }
  // Stops accepting and asks every connection to end. True where all had
  // ended by the deadline; the rest end within the socket timeouts and
  // are waited for by the destructor.
  bool stop(std::chrono::steady_clock::time_point deadline);

 private:
  void add_routes();
  bool authorised(const httplib::Request& request) const;
  void serve_stream(const httplib::Request& request, httplib::Response& response);
  void serve_status(httplib::Response& response) const;

  LiveViewConfig config_;
  LatestView& latest_;
  StreamClients& clients_;
  const LiveViewCounters& counters_;
  httplib::Server server_;
  int port_ = 0;
  std::thread thread_;
  bool stop_requested_ = false;
  std::mutex finished_mutex_;
  std::condition_variable finished_changed_;
  bool finished_ = false;
};

}  // namespace firetrack::app::liveview
