#pragma once
// One open V4L2 device, from open() to close(): the capability check, the
// format and rate negotiation, the mmap buffers and the stream. Everything it
// set up is released by its destructor, in the order the kernel wants.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "firetrack/common/expected.hpp"
#include "firetrack/drivers/v4l2/v4l2_camera.hpp"
#include "firetrack/drivers/v4l2/v4l2_camera_config.hpp"
#include "firetrack/drivers/v4l2/v4l2_syscalls.hpp"
#include "firetrack/hal/clock.hpp"

namespace firetrack::drivers::v4l2_detail {

struct DequeuedBuffer {
  std::uint32_t index = 0;
  std::uint32_t bytes_used = 0;
  std::uint32_t flags = 0;
  std::uint32_t sequence = 0;
  std::int64_t timestamp_ns = 0;  // as the kernel stamped it
  bool error_flagged = false;
  bool monotonic_timestamp = false;
};

struct SessionError {
  std::string message;  // names the device, the call and errno
  // The session cannot go on (device gone, stream stopped); where false, the
  // next wait may succeed again.
  bool device_lost = true;
};

struct PollResult {
  bool ready = false;      // false: the timeout passed
  short error_events = 0;  // POLLERR/POLLHUP/POLLNVAL, when the kernel reported them
};

class V4l2Session {
 public:
  // Runs the whole open sequence; the error names the device and what it
  // refused.
  static Expected<std::unique_ptr<V4l2Session>, std::string> open(const V4l2CameraConfig& config,
                                                                  V4l2Syscalls& syscalls);
  ~V4l2Session();
  V4l2Session(const V4l2Session&) = delete;
  V4l2Session& operator=(const V4l2Session&) = delete;

  const V4l2StreamInfo& info() const { return info_; }
  const std::string& label() const { return label_; }

  // Waits until a buffer is ready or `deadline` (on `clock`) passes; EINTR
  // is retried.
  Expected<PollResult, SessionError> wait_readable(hal::Timestamp deadline,
                                                   const hal::Clock& clock);
  // nullopt where nothing was ready after all (EAGAIN).
  Expected<std::optional<DequeuedBuffer>, SessionError> dequeue(short poll_error_events);
  std::optional<SessionError> requeue(std::uint32_t index);
  const std::uint8_t* buffer_data(std::uint32_t index) const;
  std::size_t buffer_length(std::uint32_t index) const;
  // S_CTRL; returns 0 or errno. `value` becomes what the device reports back.
  int set_control(std::uint32_t id, std::int32_t& value);

 private:
  struct MappedBuffer {
    void* address = nullptr;
    std::size_t length_bytes = 0;
  };

  V4l2Session(V4l2Syscalls& syscalls, std::string label);
  int xioctl(unsigned long request, void* argument);
  std::string failure(const std::string& what, int error_number) const;
  std::optional<std::string> open_device(const std::string& path);
  std::optional<std::string> check_capabilities();
  std::optional<std::string> negotiate_format(const V4l2CameraConfig& config);
  void negotiate_frame_rate(const V4l2CameraConfig& config);
  std::optional<std::string> start_streaming(const V4l2CameraConfig& config);

  V4l2Syscalls& syscalls_;
  const std::string label_;
  int fd_ = -1;
  bool buffers_requested_ = false;
  bool streaming_ = false;
  std::vector<MappedBuffer> buffers_;
  V4l2StreamInfo info_;
};

}  // namespace firetrack::drivers::v4l2_detail
