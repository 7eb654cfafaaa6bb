#include "firetrack/app/liveview/live_view.hpp"

#include <spdlog/spdlog.h>

#include "counters.hpp"
#include "cycle_mailbox.hpp"
#include "frame_encoder.hpp"
#include "http_server.hpp"
#include "latest_view.hpp"
#include "stream_clients.hpp"

namespace firetrack::app::liveview {

struct LiveView::Parts {
  Parts(const FiretrackConfig& config, LiveViewSeams seams)
      : copy_period(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(1.0 / config.liveview.stream_fps))),
        clients(config.liveview.max_clients),
        encoder(mailbox, latest, counters, site_view(config), config.liveview.jpeg_quality,
                std::move(seams.before_encode)),
        server(config.liveview, latest, clients, counters) {}

  std::chrono::steady_clock::duration copy_period;
  std::chrono::steady_clock::time_point next_copy_at{};
  std::size_t timeline_posted_size = 0;
  bool timeline_posted = false;

  LiveViewCounters counters;
  CycleMailbox mailbox;
  LatestView latest;
  StreamClients clients;
  FrameEncoder encoder;
  HttpServer server;
};

LiveView::LiveView(const FiretrackConfig& config, LiveViewSeams seams) {
  if (!config.liveview.enabled) return;
  try {
    auto parts = std::make_unique<Parts>(config, std::move(seams));
    parts->server.start();
    spdlog::info("live view: http://{}:{}/ ({}, at most {} stream(s))",
                 config.liveview.address.find(':') == std::string::npos
                     ? config.liveview.address
                     : "[" + config.liveview.address + "]",
                 parts->server.port(),
                 config.liveview.token.empty() ? "no token" : "token required",
                 config.liveview.max_clients);
    parts_ = std::move(parts);
  } catch (const std::exception& error) {
    spdlog::error("live view not started: {}; the robot works without it", error.what());
  }
}

LiveView::~LiveView() = default;

void LiveView::after_cycle(control::Controller& controller, const DaemonStatus& status) {
  if (!parts_) return;
  Parts& parts = *parts_;
  // The wall clock: the rate bounds the encoder's work, whatever the
  // simulated world's speed.
  const auto now = std::chrono::steady_clock::now();
  if (now < parts.next_copy_at) return;
  parts.next_copy_at = now + parts.copy_period;

  const std::size_t transitions = controller.transitions().size();
  const bool timeline_changed = !parts.timeline_posted || transitions != parts.timeline_posted_size;
  // Pixels only while somebody watches the stream.
  const bool with_frame = parts.clients.count() > 0;
  const CycleMailbox::Posted posted = parts.mailbox.post([&](CycleCopy& copy) {
    copy_status(controller, status, copy);
    if (with_frame) {
      copy_frame(controller, copy);
    } else {
      copy.has_frame = false;
    }
    if (timeline_changed) {
      copy_timeline(controller, copy.timeline);
      copy.timeline_changed = true;
    }
  });
  if (posted == CycleMailbox::Posted::busy) {
    parts.counters.frames_dropped.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (posted == CycleMailbox::Posted::replaced) {
    parts.counters.frames_dropped.fetch_add(1, std::memory_order_relaxed);
  }
  parts.counters.copies_posted.fetch_add(1, std::memory_order_relaxed);
  parts.timeline_posted_size = transitions;
  parts.timeline_posted = true;
}

void LiveView::stopping(const control::Controller&,
                        std::chrono::steady_clock::time_point deadline) {
  if (!parts_) return;
  parts_->encoder.stop();
  if (!parts_->server.stop(deadline)) {
    spdlog::warn("live view: a client connection is still closing; it ends within a second");
  }
}

bool LiveView::serving() const { return parts_ != nullptr; }

int LiveView::port() const { return parts_ ? parts_->server.port() : 0; }

LiveViewCounts LiveView::counts() const {
  if (!parts_) return {};
  return {parts_->counters.copies_posted.load(), parts_->counters.frames_dropped.load(),
          parts_->counters.frames_encoded.load(), parts_->clients.count()};
}

}  // namespace firetrack::app::liveview
