#include "latest_view.hpp"

namespace firetrack::app::liveview {

void LatestView::publish_frame(std::vector<unsigned char> jpeg) {
  // Built before the lock: the readers wait only for the swap.
  auto frame = std::make_shared<EncodedFrame>();
  frame->jpeg = std::move(jpeg);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    frame->number = ++frames_;
    frame_ = std::move(frame);
  }
  frame_published_.notify_all();
}

void LatestView::publish_status(std::shared_ptr<const nlohmann::json> status) {
  std::lock_guard<std::mutex> lock(mutex_);
  status_ = std::move(status);
}

std::shared_ptr<const EncodedFrame> LatestView::frame_after(std::uint64_t after,
                                                            std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  const bool ready = frame_published_.wait_for(
      lock, timeout, [&] { return stopped_ || (frame_ && frame_->number > after); });
  if (!ready || stopped_) return nullptr;
  return frame_;
}

std::shared_ptr<const nlohmann::json> LatestView::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

void LatestView::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
  }
  frame_published_.notify_all();
}

bool LatestView::stopped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stopped_;
}

}  // namespace firetrack::app::liveview
