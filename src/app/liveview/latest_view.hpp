#pragma once
// What the encoder has published last, for the HTTP threads: the newest
// JPEG and the newest status, each behind a shared_ptr swapped under a
// short lock, so that a reader keeps its copy as long as it sends it and
// nothing is ever queued for a slow client.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <vector>

namespace firetrack::app::liveview {

struct EncodedFrame {
  std::uint64_t number = 0;  // 1, 2, ... in the order encoded
  std::vector<unsigned char> jpeg;
};

class LatestView {
 public:
  void publish_frame(std::vector<unsigned char> jpeg);
  void publish_status(std::shared_ptr<const nlohmann::json> status);

  // The newest frame if it is newer than `after`, waiting at most `timeout`
  // for one; null on the timeout or once stopped.
  std::shared_ptr<const EncodedFrame> frame_after(std::uint64_t after,
                                                  std::chrono::milliseconds timeout);
  // Null until the first copy was encoded.
  std::shared_ptr<const nlohmann::json> status() const;

  // Wakes every waiting stream for good.
  void stop();
  bool stopped() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable frame_published_;
  std::shared_ptr<const EncodedFrame> frame_;
  std::shared_ptr<const nlohmann::json> status_;
  std::uint64_t frames_ = 0;
  bool stopped_ = false;
};

}  // namespace firetrack::app::liveview
