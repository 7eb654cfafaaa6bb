#include "stream_clients.hpp"

#include <algorithm>

namespace firetrack::app::liveview {

std::shared_ptr<StreamClient> StreamClients::try_add(std::string remote) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (static_cast<int>(clients_.size()) >= max_clients_) return nullptr;
  auto client = std::make_shared<StreamClient>();
  client->id = next_id_++;
  client->remote = std::move(remote);
  clients_.push_back(client);
  count_.store(static_cast<int>(clients_.size()), std::memory_order_relaxed);
  return client;
}

void StreamClients::remove(const std::shared_ptr<StreamClient>& client) {
  std::lock_guard<std::mutex> lock(mutex_);
  clients_.erase(std::remove(clients_.begin(), clients_.end(), client), clients_.end());
  count_.store(static_cast<int>(clients_.size()), std::memory_order_relaxed);
}

nlohmann::json StreamClients::describe() const {
  nlohmann::json list = nlohmann::json::array();
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& client : clients_) {
    list.push_back({{"id", client->id},
                    {"remote", client->remote},
                    {"frames_sent", client->frames_sent.load(std::memory_order_relaxed)}});
  }
  return list;
}

}  // namespace firetrack::app::liveview
