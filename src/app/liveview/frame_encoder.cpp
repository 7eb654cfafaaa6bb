#include "frame_encoder.hpp"

#include <spdlog/spdlog.h>

#include <opencv2/imgcodecs.hpp>

#include "overlay.hpp"

namespace firetrack::app::liveview {

FrameEncoder::FrameEncoder(CycleMailbox& mailbox, LatestView& latest, LiveViewCounters& counters,
                           SiteView site, int jpeg_quality, std::function<void()> before_encode)
    : mailbox_(mailbox),
      latest_(latest),
      counters_(counters),
      status_(site),
      jpeg_parameters_{cv::IMWRITE_JPEG_QUALITY, jpeg_quality},
      before_encode_(std::move(before_encode)),
      thread_([this] { run(); }) {}

FrameEncoder::~FrameEncoder() { stop(); }

void FrameEncoder::stop() {
  mailbox_.stop();
  if (thread_.joinable()) thread_.join();
}

void FrameEncoder::run() {
  while (mailbox_.take([this](const CycleCopy& copy) {
    if (before_encode_) before_encode_();
    try {
      encode(copy);
    } catch (const std::exception& error) {
      // A bad frame costs the view one picture, never the thread.
      spdlog::warn("live view: a frame could not be encoded: {}", error.what());
    }
  })) {
  }
}

void FrameEncoder::encode(const CycleCopy& copy) {
  if (copy.has_frame) {
    draw_overlay(copy, canvas_);
    if (cv::imencode(".jpg", canvas_, jpeg_, jpeg_parameters_)) {
      latest_.publish_frame(jpeg_);
      counters_.frames_encoded.fetch_add(1, std::memory_order_relaxed);
    }
  }
  latest_.publish_status(std::make_shared<const nlohmann::json>(status_.build(copy)));
}

}  // namespace firetrack::app::liveview
