#pragma once
// The MJPEG streams being served: at most max_clients at once, each with
// the frames sent to it, for status.json.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace firetrack::app::liveview {

struct StreamClient {
  std::uint64_t id = 0;
  std::string remote;  // address:port
  std::atomic<std::uint64_t> frames_sent{0};
};

class StreamClients {
 public:
  explicit StreamClients(int max_clients) : max_clients_(max_clients) {}

  // Null where max_clients streams are served already.
  std::shared_ptr<StreamClient> try_add(std::string remote);
  void remove(const std::shared_ptr<StreamClient>& client);

  // Lock-free, for the control thread: is anybody watching?
  int count() const { return count_.load(std::memory_order_relaxed); }
  int max_clients() const { return max_clients_; }
  // [{"id", "remote", "frames_sent"}, ...]
  nlohmann::json describe() const;

 private:
  const int max_clients_;
  mutable std::mutex mutex_;
  std::vector<std::shared_ptr<StreamClient>> clients_;
  std::uint64_t next_id_ = 1;
  std::atomic<int> count_{0};
};

}  // namespace firetrack::app::liveview
