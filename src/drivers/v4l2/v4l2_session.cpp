#include "v4l2_session.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numeric>

#include "firetrack/common/errno_text.hpp"
#include "fourcc.hpp"

namespace firetrack::drivers::v4l2_detail {

namespace {

// A signal storm must not turn a retry loop into a hang.
constexpr int kMaxInterruptedRetries = 100;
constexpr int kMinBuffers = 4;
// ENUM_FMT lists a handful of formats; the bound guards against a driver
// that never answers EINVAL.
constexpr std::uint32_t kMaxFormatsListed = 64;

std::string device_label(const std::string& configured, const std::string& resolved) {
  if (configured == resolved) return "camera " + configured;
  return "camera " + configured + " (" + resolved + ")";
}

std::string resolve(const std::string& configured) {
  // A udev symlink (/dev/v4l/by-id/...) names the same camera whichever USB
  // port it enumerated on; open the node it points to and name both.
  std::error_code error;
  const std::filesystem::path canonical = std::filesystem::canonical(configured, error);
  return error ? configured : canonical.string();
}

std::string fixed_string(const __u8* text, std::size_t capacity) {
  const char* characters = reinterpret_cast<const char*>(text);
  return std::string(characters, strnlen(characters, capacity));
}

std::string events_text(short events) {
  std::string text;
  const auto add = [&text](const char* name) {
    if (!text.empty()) text += '|';
    text += name;
  };
  if ((events & POLLERR) != 0) add("POLLERR");
  if ((events & POLLHUP) != 0) add("POLLHUP");
  if ((events & POLLNVAL) != 0) add("POLLNVAL");
  return text;
}

int bytes_per_pixel(V4l2PixelFormat format) { return format == V4l2PixelFormat::yuyv ? 2 : 1; }

}  // namespace

V4l2Session::V4l2Session(V4l2Syscalls& syscalls, std::string label)
    : syscalls_(syscalls), label_(std::move(label)) {}

Expected<std::unique_ptr<V4l2Session>, std::string> V4l2Session::open(
    const V4l2CameraConfig& config, V4l2Syscalls& syscalls) {
  const std::string resolved = resolve(config.device);
  std::unique_ptr<V4l2Session> session(
      new V4l2Session(syscalls, device_label(config.device, resolved)));
  session->info_.device = config.device;
  session->info_.resolved_path = resolved;
  // Each step leaves what it set up in the session, whose destructor
  // releases it if a later step fails.
  if (auto error = session->open_device(resolved)) return unexpected(*error);
  if (auto error = session->check_capabilities()) return unexpected(*error);
  if (auto error = session->negotiate_format(config)) return unexpected(*error);
  session->negotiate_frame_rate(config);
  if (auto error = session->start_streaming(config)) return unexpected(*error);
  return session;
}

V4l2Session::~V4l2Session() {
  // Errors are ignored: after an unplug every call fails, and there is
  // nothing left to do but let go.
  if (streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    xioctl(VIDIOC_STREAMOFF, &type);
  }
  for (const MappedBuffer& buffer : buffers_) syscalls_.munmap(buffer.address, buffer.length_bytes);
  if (buffers_requested_) {
    v4l2_requestbuffers request{};
    request.count = 0;
    request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    request.memory = V4L2_MEMORY_MMAP;
    xioctl(VIDIOC_REQBUFS, &request);
  }
  if (fd_ >= 0) syscalls_.close(fd_);
}

int V4l2Session::xioctl(unsigned long request, void* argument) {
  int result = -1;
  for (int attempt = 0; attempt < kMaxInterruptedRetries; ++attempt) {
    result = syscalls_.ioctl(fd_, request, argument);
    if (result >= 0 || errno != EINTR) break;
  }
  return result;
}

std::string V4l2Session::failure(const std::string& what, int error_number) const {
  return label_ + ": " + what + ": " + errno_text(error_number);
}

std::optional<std::string> V4l2Session::open_device(const std::string& path) {
  for (int attempt = 0; attempt < kMaxInterruptedRetries; ++attempt) {
    fd_ = syscalls_.open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (fd_ >= 0 || errno != EINTR) break;
  }
  if (fd_ >= 0) return std::nullopt;
  const int error_number = errno;
  std::string hint;
  if (error_number == ENOENT) hint = " (is the camera plugged in? v4l2-ctl --list-devices)";
  if (error_number == EACCES) hint = " (the daemon's user needs to be in the 'video' group)";
  if (error_number == EBUSY) hint = " (another program holds it)";
  return "cannot open " + label_ + ": " + errno_text(error_number) + hint;
}

std::optional<std::string> V4l2Session::check_capabilities() {
  v4l2_capability capability{};
  if (xioctl(VIDIOC_QUERYCAP, &capability) < 0) {
    const int error_number = errno;
    if (error_number == ENOTTY || error_number == EINVAL) {
      return label_ + " is not a V4L2 device (VIDIOC_QUERYCAP: " + errno_text(error_number) + ")";
    }
    return failure("VIDIOC_QUERYCAP failed", error_number);
  }
  info_.card = fixed_string(capability.card, sizeof capability.card);
  info_.driver = fixed_string(capability.driver, sizeof capability.driver);
  // `capabilities` describes the whole physical device; the node opened
  // may be only part of it (a UVC camera's metadata node, say).
  const std::uint32_t caps = (capability.capabilities & V4L2_CAP_DEVICE_CAPS) != 0
                                 ? capability.device_caps
                                 : capability.capabilities;
  const std::string which = label_ + " ('" + info_.card + "', driver " + info_.driver + ")";
  if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0) {
    std::string hint = " (a UVC camera has a second node for metadata: use the other one)";
    if ((caps & V4L2_CAP_VIDEO_CAPTURE_MPLANE) != 0) {
      hint = " (it captures multi-planar only, which this driver does not support)";
    }
    return which + " cannot capture video: no V4L2_CAP_VIDEO_CAPTURE" + hint;
  }
  if ((caps & V4L2_CAP_STREAMING) == 0) {
    return which + " cannot stream: no V4L2_CAP_STREAMING (mmap streaming I/O is needed)";
  }
  return std::nullopt;
}

std::optional<std::string> V4l2Session::negotiate_format(const V4l2CameraConfig& config) {
  const std::vector<std::uint32_t> acceptable = fourccs_for(config.pixel_format);
  std::vector<std::uint32_t> offered;
  for (std::uint32_t index = 0; index < kMaxFormatsListed; ++index) {
    v4l2_fmtdesc description{};
    description.index = index;
    description.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(VIDIOC_ENUM_FMT, &description) < 0) {
      if (errno == EINVAL) break;  // the end of the list
      return failure("VIDIOC_ENUM_FMT failed", errno);
    }
    offered.push_back(description.pixelformat);
  }
  std::optional<std::uint32_t> chosen;
  for (const std::uint32_t candidate : acceptable) {
    if (std::find(offered.begin(), offered.end(), candidate) != offered.end()) {
      chosen = candidate;
      break;
    }
  }
  if (!chosen) {
    std::string list;
    for (const std::uint32_t fourcc : offered) {
      if (!list.empty()) list += ", ";
      list += fourcc_text(fourcc);
    }
    return label_ + " does not offer " + fourcc_text(acceptable.front()) + " (pixel_format = \"" +
           std::string(to_string(config.pixel_format)) + "\"); it offers " +
           (list.empty() ? "no capture format at all" : list);
  }

  const std::string wanted = std::to_string(config.width_px) + "x" +
                             std::to_string(config.height_px) + " " + fourcc_text(*chosen);
  v4l2_format format{};
  format.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  format.fmt.pix.width = static_cast<std::uint32_t>(config.width_px);
  format.fmt.pix.height = static_cast<std::uint32_t>(config.height_px);
  format.fmt.pix.pixelformat = *chosen;
  format.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(VIDIOC_S_FMT, &format) < 0) {
    const int error_number = errno;
    if (error_number == EBUSY) {
      return failure("VIDIOC_S_FMT " + wanted +
                         " refused: the device is busy (another program "
                         "streaming from it?)",
                     error_number);
    }
    return failure("VIDIOC_S_FMT " + wanted + " refused", error_number);
  }
  // What the driver holds now, not what it echoed: some adjust silently.
  format = v4l2_format{};
  format.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(VIDIOC_G_FMT, &format) < 0) return failure("VIDIOC_G_FMT failed", errno);
  const v4l2_pix_format& pix = format.fmt.pix;
  const std::string got = std::to_string(pix.width) + "x" + std::to_string(pix.height) + " " +
                          fourcc_text(pix.pixelformat);
  if (pix.pixelformat != *chosen || pix.width != static_cast<std::uint32_t>(config.width_px) ||
      pix.height != static_cast<std::uint32_t>(config.height_px)) {
    return label_ + " set " + got + " instead of the configured " + wanted +
           " (v4l2-ctl --list-formats-ext lists the sizes it offers)";
  }
  info_.fourcc = fourcc_text(pix.pixelformat);
  info_.width_px = static_cast<int>(pix.width);
  info_.height_px = static_cast<int>(pix.height);
  info_.image_size_bytes = pix.sizeimage;
  if (config.pixel_format == V4l2PixelFormat::mjpeg) {
    info_.bytes_per_line = 0;
    return std::nullopt;
  }
  const std::uint32_t row_bytes =
      pix.width * static_cast<std::uint32_t>(bytes_per_pixel(config.pixel_format));
  const std::uint32_t bytes_per_line = pix.bytesperline == 0 ? row_bytes : pix.bytesperline;
  if (bytes_per_line < row_bytes) {
    return label_ + " reports " + std::to_string(bytes_per_line) +
           " bytes per line, fewer than the " + std::to_string(row_bytes) + " a " + got +
           " row needs";
  }
  const std::uint64_t image_bytes = static_cast<std::uint64_t>(bytes_per_line) * pix.height;
  if (pix.sizeimage < image_bytes) {
    return label_ + " reports an image size of " + std::to_string(pix.sizeimage) +
           " bytes, fewer than the " + std::to_string(image_bytes) + " a " + got + " image needs";
  }
  info_.bytes_per_line = static_cast<int>(bytes_per_line);
  return std::nullopt;
}

void V4l2Session::negotiate_frame_rate(const V4l2CameraConfig& config) {
  // timeperframe is a fraction: 30 fps is 1/30 s, 7.5 fps is 2/15 s.
  const auto millihertz = static_cast<std::uint32_t>(std::lround(config.fps * 1000.0));
  const std::uint32_t divisor = std::gcd(1000U, millihertz);
  v4l2_streamparm parameters{};
  parameters.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  const bool readable = xioctl(VIDIOC_G_PARM, &parameters) == 0;
  const bool settable =
      readable && (parameters.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) != 0;
  if (settable) {
    parameters.parm.capture.timeperframe.numerator = 1000U / divisor;
    parameters.parm.capture.timeperframe.denominator = millihertz / divisor;
    if (xioctl(VIDIOC_S_PARM, &parameters) < 0) {
      spdlog::warn("{}: VIDIOC_S_PARM {} fps refused: {}; it runs at its own rate", label_,
                   config.fps, errno_text(errno));
      parameters = v4l2_streamparm{};
      parameters.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      xioctl(VIDIOC_G_PARM, &parameters);
    }
  } else {
    if (!readable) parameters.parm.capture = v4l2_captureparm{};
    spdlog::warn(
        "{}: the frame rate cannot be set (no V4L2_CAP_TIMEPERFRAME); it runs at its "
        "own rate",
        label_);
  }
  const v4l2_fract& period = parameters.parm.capture.timeperframe;
  info_.fps = period.numerator == 0 || period.denominator == 0
                  ? 0.0
                  : static_cast<double>(period.denominator) / period.numerator;
  if (info_.fps == 0.0) {
    spdlog::warn("{}: reports no frame rate", label_);
  } else if (std::abs(info_.fps - config.fps) > 0.01 * config.fps) {
    spdlog::warn("{}: runs at {:.3g} fps, not the configured {:.3g} fps", label_, info_.fps,
                 config.fps);
  }
}

std::optional<std::string> V4l2Session::start_streaming(const V4l2CameraConfig& config) {
  v4l2_requestbuffers request{};
  request.count = static_cast<std::uint32_t>(config.buffer_count);
  request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  request.memory = V4L2_MEMORY_MMAP;
  if (xioctl(VIDIOC_REQBUFS, &request) < 0) {
    const int error_number = errno;
    if (error_number == EINVAL) {
      return failure("VIDIOC_REQBUFS: mmap streaming is not supported", error_number);
    }
    return failure("VIDIOC_REQBUFS " + std::to_string(config.buffer_count) + " buffers failed",
                   error_number);
  }
  buffers_requested_ = true;
  if (request.count < static_cast<std::uint32_t>(kMinBuffers)) {
    return label_ + " granted only " + std::to_string(request.count) + " of " +
           std::to_string(config.buffer_count) + " mmap buffers; at least " +
           std::to_string(kMinBuffers) + " are needed to stream without dropping frames";
  }
  if (request.count != static_cast<std::uint32_t>(config.buffer_count)) {
    spdlog::info("{}: granted {} buffers ({} asked)", label_, request.count, config.buffer_count);
  }
  for (std::uint32_t index = 0; index < request.count; ++index) {
    v4l2_buffer buffer{};
    buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buffer.memory = V4L2_MEMORY_MMAP;
    buffer.index = index;
    if (xioctl(VIDIOC_QUERYBUF, &buffer) < 0) {
      return failure("VIDIOC_QUERYBUF " + std::to_string(index) + " failed", errno);
    }
    void* address = syscalls_.mmap(nullptr, buffer.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_,
                                   static_cast<off_t>(buffer.m.offset));
    if (address == MAP_FAILED) {
      return failure("mmap of buffer " + std::to_string(index) + " failed", errno);
    }
    buffers_.push_back({address, buffer.length});
  }
  for (std::uint32_t index = 0; index < request.count; ++index) {
    if (auto error = requeue(index)) return error->message;
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(VIDIOC_STREAMON, &type) < 0) return failure("VIDIOC_STREAMON failed", errno);
  streaming_ = true;
  info_.buffer_count = static_cast<int>(request.count);
  return std::nullopt;
}

Expected<PollResult, SessionError> V4l2Session::wait_readable(hal::Timestamp deadline,
                                                              const hal::Clock& clock) {
  pollfd descriptor{};
  descriptor.fd = fd_;
  descriptor.events = POLLIN;
  for (int attempt = 0; attempt < kMaxInterruptedRetries; ++attempt) {
    // The wait is the kernel's poll, so that a frame ends it at once; how
    // long it may last comes from the camera's clock.
    const auto remaining = deadline - clock.now();
    // Rounded up, so that a wait never spins on a zero timeout.
    const auto remaining_ms = std::chrono::ceil<std::chrono::milliseconds>(remaining).count();
    const int timeout_ms = static_cast<int>(std::clamp<std::int64_t>(remaining_ms, 0, INT_MAX));
    descriptor.revents = 0;
    const int ready = syscalls_.poll(&descriptor, 1, timeout_ms);
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) return unexpected(SessionError{failure("poll failed", errno), true});
    if (ready == 0) return PollResult{false, 0};
    const short error_events =
        static_cast<short>(descriptor.revents & (POLLERR | POLLHUP | POLLNVAL));
    return PollResult{true, error_events};
  }
  // Interrupted every time: report it as a timeout, the caller retries.
  return PollResult{false, 0};
}

Expected<std::optional<DequeuedBuffer>, SessionError> V4l2Session::dequeue(
    short poll_error_events) {
  v4l2_buffer buffer{};
  buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buffer.memory = V4L2_MEMORY_MMAP;
  if (xioctl(VIDIOC_DQBUF, &buffer) < 0) {
    const int error_number = errno;
    const std::string after_poll =
        poll_error_events == 0
            ? std::string()
            : " after poll reported " + events_text(poll_error_events) + " (unplugged?)";
    if (error_number == EAGAIN && poll_error_events == 0) return std::optional<DequeuedBuffer>{};
    if (error_number == EAGAIN) {
      return unexpected(SessionError{
          label_ + ": poll reported " + events_text(poll_error_events) +
              " and no buffer is ready: the device is gone or stopped streaming (unplugged?)",
          true});
    }
    // EIO is the one error the spec calls possibly temporary (signal loss).
    return unexpected(SessionError{failure("VIDIOC_DQBUF failed" + after_poll, error_number),
                                   error_number != EIO});
  }
  if (buffer.index >= buffers_.size()) {
    return unexpected(SessionError{label_ + ": VIDIOC_DQBUF returned buffer index " +
                                       std::to_string(buffer.index) + " of only " +
                                       std::to_string(buffers_.size()),
                                   true});
  }
  DequeuedBuffer dequeued;
  dequeued.index = buffer.index;
  dequeued.bytes_used = buffer.bytesused;
  dequeued.flags = buffer.flags;
  dequeued.sequence = buffer.sequence;
  dequeued.timestamp_ns = static_cast<std::int64_t>(buffer.timestamp.tv_sec) * 1'000'000'000 +
                          static_cast<std::int64_t>(buffer.timestamp.tv_usec) * 1'000;
  dequeued.error_flagged = (buffer.flags & V4L2_BUF_FLAG_ERROR) != 0;
  dequeued.monotonic_timestamp =
      (buffer.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  return std::optional<DequeuedBuffer>(dequeued);
}

std::optional<SessionError> V4l2Session::requeue(std::uint32_t index) {
  v4l2_buffer buffer{};
  buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buffer.memory = V4L2_MEMORY_MMAP;
  buffer.index = index;
  if (xioctl(VIDIOC_QBUF, &buffer) < 0) {
    return SessionError{failure("VIDIOC_QBUF " + std::to_string(index) + " failed", errno), true};
  }
  return std::nullopt;
}

const std::uint8_t* V4l2Session::buffer_data(std::uint32_t index) const {
  return static_cast<const std::uint8_t*>(buffers_.at(index).address);
}

std::size_t V4l2Session::buffer_length(std::uint32_t index) const {
  return buffers_.at(index).length_bytes;
}

int V4l2Session::set_control(std::uint32_t id, std::int32_t& value) {
  v4l2_control control{};
  control.id = id;
  control.value = value;
  if (xioctl(VIDIOC_S_CTRL, &control) < 0) return errno;
  value = control.value;
  return 0;
}

}  // namespace firetrack::drivers::v4l2_detail
