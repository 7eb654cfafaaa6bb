#pragma once
// The live view beside the control loop (docs/liveview.md): a read-only
// page over HTTP with the camera stream, the state, the joints, a map and
// the last incident's timeline. After a cycle it copies, at most
// stream_fps times a second, the frame and the status into a one-slot
// mailbox without waiting (a copy the encoder is not ready for is dropped
// and counted); its own threads draw, encode and serve.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>

#include "firetrack/app/config/config.hpp"
#include "firetrack/app/daemon/daemon.hpp"

namespace firetrack::app::liveview {

struct LiveViewSeams {
  // Runs on the encoder's thread before each copy is drawn, the slot held:
  // a test holds the encoder busy here.
  std::function<void()> before_encode;
};

struct LiveViewCounts {
  std::uint64_t copies_posted = 0;
  std::uint64_t frames_dropped = 0;
  std::uint64_t frames_encoded = 0;
  int stream_clients = 0;
};

class LiveView final : public CycleObserver {
 public:
  // Starts the server where [liveview] enables it. One that cannot listen
  // (the port in use, say) is logged as an error and left off: fighting a
  // fire does not need it.
  explicit LiveView(const FiretrackConfig& config, LiveViewSeams seams = {});
  ~LiveView() override;
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  void after_cycle(control::Controller& controller, const DaemonStatus& status) override;
  void stopping(const control::Controller& controller,
                std::chrono::steady_clock::time_point deadline) override;

  bool serving() const;
  int port() const;  // 0 where not serving
  LiveViewCounts counts() const;

 private:
  struct Parts;
  std::unique_ptr<Parts> parts_;
};

}  // namespace firetrack::app::liveview
