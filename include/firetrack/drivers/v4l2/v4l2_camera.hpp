#pragma once
// A V4L2 capture device (a USB/UVC or CSI camera) as the controller's
// hal::Camera: mmap streaming, frames handed out without a copy where the
// format allows, the kernel's monotonic capture time on every frame, and the
// exposure profile of the filter position that was requested last.
//
// Threads: wait_for_frame() and reopen() belong to one thread (the control
// cycle); error(), is_open(), stats() and stream_info() may be called from
// any thread.

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>

#include "firetrack/common/log_throttle.hpp"
#include "firetrack/drivers/v4l2/v4l2_camera_config.hpp"
#include "firetrack/drivers/v4l2/v4l2_syscalls.hpp"
#include "firetrack/hal/camera.hpp"
#include "firetrack/hal/clock.hpp"
#include "firetrack/hal/filter_switch.hpp"

namespace firetrack::drivers {

struct V4l2CameraStats {
  std::uint64_t frames_delivered = 0;
  std::uint64_t frames_dropped = 0;        // gaps in the kernel's sequence numbers
  std::uint64_t frames_error_flagged = 0;  // V4L2_BUF_FLAG_ERROR: requeued unread
  std::uint64_t frames_corrupt = 0;        // a JPEG that does not decode or has the wrong size
  std::uint64_t frames_short = 0;          // fewer bytes than a YUYV/GREY image needs
  std::uint64_t timeouts = 0;
  std::uint64_t controls_refused = 0;  // S_CTRL writes the device refused
  std::uint64_t failures = 0;          // wait_for_frame calls that returned failed
  std::uint64_t opens = 0;             // successful open sequences (the first and reopens)
};

// What the device actually set, once open.
struct V4l2StreamInfo {
  std::string device;         // as configured
  std::string resolved_path;  // the node a symlink points to
  std::string card;           // VIDIOC_QUERYCAP's names, for the record
  std::string driver;
  std::string fourcc;  // "YUYV", "MJPG", "JPEG" or "GREY"
  int width_px = 0;
  int height_px = 0;
  int bytes_per_line = 0;  // 0 for compressed formats
  std::uint32_t image_size_bytes = 0;
  double fps = 0.0;  // the rate the device reports; 0 where it reports none
  int buffer_count = 0;
};

namespace v4l2_detail {
class V4l2Session;
class FrameConverter;
struct DequeuedBuffer;
}  // namespace v4l2_detail

class V4l2Camera final : public hal::Camera {
 public:
  // Runs the open sequence at once; where it fails, is_open() is false,
  // error() says why and wait_for_frame() returns failed until reopen().
  // Waits, log intervals and the stamp of a frame without the kernel's own
  // are on `clock`, which outlives the camera (CLOCK_MONOTONIC on the
  // robot, like the kernel's stamps).
  V4l2Camera(V4l2CameraConfig config, const hal::FilterSwitch& filter, const hal::Clock& clock,
             V4l2Syscalls& syscalls = real_v4l2_syscalls());
  ~V4l2Camera() override;
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;

  hal::CameraResult wait_for_frame(hal::Duration timeout, hal::Frame& frame) override;
  std::string error() const override;

  // Closes everything (stream, buffers, file) and runs the whole open
  // sequence again, e.g. after the camera was unplugged and plugged back.
  // Invalidates the last frame. Returns false, with error() saying why, where
  // the device still cannot be opened.
  bool reopen() override;

  bool is_open() const;
  V4l2CameraStats stats() const;
  std::optional<V4l2StreamInfo> stream_info() const;

 private:
  enum class Outcome { delivered, dropped, failed };

  hal::CameraResult wait_unguarded(hal::Duration timeout, hal::Frame& frame);
  bool open_session();
  void close_session();
  // Records the failure; where the device is lost, closes the session so
  // that every later call fails the same way until reopen().
  hal::CameraResult fail(const std::string& message, bool device_lost);
  bool release_held_buffer();
  void apply_profile_if_requested_changed();
  Outcome take_buffer(const v4l2_detail::DequeuedBuffer& buffer, hal::Frame& frame);
  Outcome drop(const v4l2_detail::DequeuedBuffer& buffer, std::uint64_t V4l2CameraStats::*counter,
               const std::string& problem);
  std::uint64_t track_sequence(std::uint32_t kernel_sequence);
  hal::Timestamp capture_time(const v4l2_detail::DequeuedBuffer& buffer);
  void count(std::uint64_t V4l2CameraStats::*counter, std::uint64_t amount = 1);

  const V4l2CameraConfig config_;
  const hal::FilterSwitch& filter_;
  const hal::Clock& clock_;
  V4l2Syscalls& syscalls_;

  // Owned by the thread that calls wait_for_frame().
  std::unique_ptr<v4l2_detail::V4l2Session> session_;
  std::unique_ptr<v4l2_detail::FrameConverter> converter_;
  std::unique_ptr<LogThrottle> drop_log_;
  std::unique_ptr<LogThrottle> failure_log_;
  std::optional<std::uint32_t> held_buffer_;  // the zero-copy frame handed out last
  hal::FilterPosition profile_applied_for_ = hal::FilterPosition::unknown;
  std::optional<std::uint32_t> last_kernel_sequence_;  // this session's last
  std::optional<std::uint64_t> last_frame_sequence_;   // across sessions
  std::set<std::uint32_t> refusals_logged_;
  std::set<std::uint32_t> adjustments_logged_;
  bool clock_fallback_logged_ = false;

  mutable std::mutex status_mutex_;
  std::string error_;
  V4l2CameraStats stats_;
  std::optional<V4l2StreamInfo> stream_info_;
};

}  // namespace firetrack::drivers
