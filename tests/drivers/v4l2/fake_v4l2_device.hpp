#pragma once
// A V4L2 capture device in memory, behind the same V4l2Syscalls interface as
// the kernel: it answers the ioctls the camera makes (QUERYCAP, ENUM_FMT,
// S_FMT/G_FMT, G_PARM/S_PARM, REQBUFS, QUERYBUF, QBUF, DQBUF, STREAMON/OFF,
// S_CTRL/G_CTRL), "mmaps" its own buffers, fills them with the test card,
// and plays a script of events (frames, timeouts, EINTR, EIO, an unplug).
// Every call the V4L2 protocol forbids (queueing a queued buffer, streaming
// without buffers, an unknown mapping) is recorded as a protocol error.

#include <linux/videodev2.h>

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "firetrack/drivers/v4l2/v4l2_syscalls.hpp"

namespace firetrack::drivers::testing {

enum class FakeEvent {
  frame,             // the next frame (FakeFrame)
  poll_timeout,      // poll returns 0
  poll_interrupted,  // poll fails with EINTR
  dqbuf_io_error,    // poll says readable, DQBUF fails with EIO
  unplug_at_poll,    // the device vanishes: poll reports POLLERR|POLLHUP, then ENODEV
  unplug_at_dqbuf,   // the device vanishes: poll says readable, DQBUF fails with ENODEV
};

enum class FakeJpeg { good, garbage, truncated, wrong_size };

struct FakeFrame {
  std::uint32_t sequence_step = 1;  // above 1: the device lost the frames in between
  bool error_flag = false;          // V4L2_BUF_FLAG_ERROR
  std::optional<std::uint32_t> bytes_used;
  FakeJpeg jpeg = FakeJpeg::good;

  static FakeFrame after_lost(std::uint32_t lost_frames) {
    FakeFrame frame;
    frame.sequence_step = lost_frames + 1;
    return frame;
  }
  static FakeFrame flagged() {
    FakeFrame frame;
    frame.error_flag = true;
    return frame;
  }
  static FakeFrame with_bytes_used(std::uint32_t bytes) {
    FakeFrame frame;
    frame.bytes_used = bytes;
    return frame;
  }
  static FakeFrame with_jpeg(FakeJpeg jpeg) {
    FakeFrame frame;
    frame.jpeg = jpeg;
    return frame;
  }
};

struct FakeDeviceOptions {
  std::string path = "/dev/fake-video0";
  // Of the whole physical device, and of the node (device_caps).
  std::uint32_t capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING | V4L2_CAP_DEVICE_CAPS;
  std::uint32_t device_caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
  std::vector<std::uint32_t> formats = {V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_GREY};
  bool refuse_format = false;  // S_FMT fails with EINVAL
  // What S_FMT sets whatever is asked, where given.
  std::optional<std::pair<std::uint32_t, std::uint32_t>> forced_size;
  std::optional<std::uint32_t> forced_format;
  std::uint32_t row_padding_bytes = 8;  // bytesperline beyond the pixels
  bool timeperframe_settable = true;
  std::optional<v4l2_fract> forced_timeperframe;  // the rate it runs at whatever is asked
  std::uint32_t max_buffers = 8;
  std::uint32_t timestamp_flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  std::set<std::uint32_t> refused_controls;  // S_CTRL fails with EINVAL
  int open_error = 0;                        // open() fails with this errno
};

class FakeV4l2Device final : public V4l2Syscalls {
 public:
  static constexpr std::int64_t kFirstTimestampUs = 1'000'000'000;  // 1000 s after boot
  static constexpr std::int64_t kFramePeriodUs = 33'333;

  explicit FakeV4l2Device(FakeDeviceOptions options = {});
  ~FakeV4l2Device() override;

  FakeDeviceOptions& options() { return options_; }

  // The script; once it runs out, every poll finds a good frame.
  void push(FakeEvent event);
  void push_frame(FakeFrame frame);
  // The camera is back after an unplug: its node opens again, as a new
  // device (no buffers, controls at their defaults).
  void replug();

  // What the device has seen.
  int open_fd_count() const { return static_cast<int>(open_fds_.size()); }
  int successful_opens() const { return successful_opens_; }
  std::size_t mapping_count() const { return mappings_.size(); }
  std::size_t queued_count() const { return queue_.size(); }
  std::size_t buffer_count() const { return buffers_.size(); }
  bool streaming() const { return streaming_; }
  const std::vector<std::string>& protocol_errors() const { return protocol_errors_; }
  const std::vector<std::pair<std::uint32_t, std::int32_t>>& control_writes() const {
    return control_writes_;
  }
  void clear_control_writes() { control_writes_.clear(); }
  // The last frame handed out.
  std::uint32_t last_sequence() const { return last_sequence_; }
  std::int64_t last_timestamp_ns() const { return last_timestamp_us_ * 1000; }
  std::uint32_t last_buffer_index() const { return last_buffer_index_; }
  std::uint32_t bytes_per_line() const { return format_.bytesperline; }

  int open(const char* path, int flags) override;
  int close(int fd) override;
  int ioctl(int fd, unsigned long request, void* argument) override;
  void* mmap(void* address, std::size_t length_bytes, int protection, int flags, int fd,
             off_t offset_bytes) override;
  int munmap(void* address, std::size_t length_bytes) override;
  int poll(pollfd* fds, nfds_t count, int timeout_ms) override;

 private:
  struct Step {
    FakeEvent event = FakeEvent::frame;
    FakeFrame frame;
  };
  struct Buffer {
    std::vector<std::uint8_t> memory;
    std::uint32_t offset = 0;
  };

  int fail(int error_number);
  int misuse(int error_number, const std::string& what);
  bool alive(int fd) const;
  Step front() const;
  void unplug();
  void free_buffers();
  void set_format(std::uint32_t width, std::uint32_t height, std::uint32_t pixelformat);
  void fill(Buffer& buffer, const FakeFrame& frame, std::uint32_t sequence, v4l2_buffer& out);

  int query_capabilities(v4l2_capability& capability) const;
  int enumerate_format(v4l2_fmtdesc& description);
  int apply_format(v4l2_format& format);
  int stream_parameters(v4l2_streamparm& parameters, bool set);
  int request_buffers(v4l2_requestbuffers& request);
  int query_buffer(v4l2_buffer& buffer);
  int queue_buffer(const v4l2_buffer& buffer);
  int dequeue_buffer(v4l2_buffer& buffer);
  int stream(bool on);

  FakeDeviceOptions options_;
  std::deque<Step> script_;
  bool unplugged_ = false;
  int generation_ = 0;           // bumped by each unplug; older fds are dead
  std::map<int, int> open_fds_;  // fd -> generation
  int next_fd_ = 100;
  int successful_opens_ = 0;
  v4l2_pix_format format_{};
  v4l2_fract timeperframe_{1, 30};
  std::vector<std::unique_ptr<Buffer>> buffers_;
  std::vector<std::unique_ptr<Buffer>> released_;  // kept while the app may still map them
  std::deque<std::uint32_t> queue_;
  std::map<const void*, std::size_t> mappings_;
  bool streaming_ = false;
  std::uint32_t next_sequence_ = 0;
  std::uint32_t last_sequence_ = 0;
  std::int64_t last_timestamp_us_ = 0;
  std::uint32_t last_buffer_index_ = 0;
  std::map<std::uint32_t, std::int32_t> controls_;
  std::vector<std::pair<std::uint32_t, std::int32_t>> control_writes_;
  std::vector<std::string> protocol_errors_;
};

}  // namespace firetrack::drivers::testing
