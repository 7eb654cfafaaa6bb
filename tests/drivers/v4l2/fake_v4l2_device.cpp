#include "fake_v4l2_device.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <opencv2/imgcodecs.hpp>

#include "test_card.hpp"

namespace firetrack::drivers::testing {

namespace {

constexpr std::uint32_t kBufferOffsetStep = 1U << 20;  // fake page-aligned mmap offsets

void copy_name(__u8* target, std::size_t capacity, const char* name) {
  std::strncpy(reinterpret_cast<char*>(target), name, capacity - 1);
}

std::vector<std::uint8_t> encode_jpeg(const cv::Mat& image) {
  std::vector<std::uint8_t> encoded;
  cv::imencode(".jpg", image, encoded, {cv::IMWRITE_JPEG_QUALITY, 95});
  return encoded;
}

}  // namespace

FakeV4l2Device::FakeV4l2Device(FakeDeviceOptions options) : options_(std::move(options)) {
  set_format(640, 480, options_.formats.empty() ? V4L2_PIX_FMT_YUYV : options_.formats.front());
}

FakeV4l2Device::~FakeV4l2Device() = default;

void FakeV4l2Device::push(FakeEvent event) { script_.push_back({event, {}}); }
void FakeV4l2Device::push_frame(FakeFrame frame) { script_.push_back({FakeEvent::frame, frame}); }

int FakeV4l2Device::fail(int error_number) {
  errno = error_number;
  return -1;
}

int FakeV4l2Device::misuse(int error_number, const std::string& what) {
  protocol_errors_.push_back(what);
  return fail(error_number);
}

bool FakeV4l2Device::alive(int fd) const {
  const auto found = open_fds_.find(fd);
  return found != open_fds_.end() && found->second == generation_ && !unplugged_;
}

FakeV4l2Device::Step FakeV4l2Device::front() const {
  return script_.empty() ? Step{} : script_.front();
}

void FakeV4l2Device::unplug() {
  unplugged_ = true;
  ++generation_;
  streaming_ = false;
  queue_.clear();
}

void FakeV4l2Device::replug() {
  unplugged_ = false;
  free_buffers();
  controls_.clear();
  set_format(640, 480, options_.formats.empty() ? V4L2_PIX_FMT_YUYV : options_.formats.front());
}

void FakeV4l2Device::free_buffers() {
  for (auto& buffer : buffers_) released_.push_back(std::move(buffer));
  buffers_.clear();
  queue_.clear();
}

void FakeV4l2Device::set_format(std::uint32_t width, std::uint32_t height,
                                std::uint32_t pixelformat) {
  format_ = v4l2_pix_format{};
  format_.width = width;
  format_.height = height;
  format_.pixelformat = pixelformat;
  format_.field = V4L2_FIELD_NONE;
  if (pixelformat == V4L2_PIX_FMT_YUYV) {
    format_.bytesperline = width * 2 + options_.row_padding_bytes;
    format_.sizeimage = format_.bytesperline * height;
  } else if (pixelformat == V4L2_PIX_FMT_GREY) {
    format_.bytesperline = width + options_.row_padding_bytes;
    format_.sizeimage = format_.bytesperline * height;
  } else {
    format_.bytesperline = 0;  // compressed: the size of the largest JPEG
    format_.sizeimage = width * height * 2 + 4096;
  }
}

int FakeV4l2Device::open(const char* path, int /*flags*/) {
  if (options_.open_error != 0) return fail(options_.open_error);
  if (unplugged_ || path != options_.path) return fail(ENOENT);
  const int fd = next_fd_++;
  open_fds_[fd] = generation_;
  ++successful_opens_;
  return fd;
}

int FakeV4l2Device::close(int fd) {
  if (open_fds_.erase(fd) == 0) return misuse(EBADF, "close of an fd that is not open");
  return 0;
}

int FakeV4l2Device::ioctl(int fd, unsigned long request, void* argument) {
  if (open_fds_.count(fd) == 0) return misuse(EBADF, "ioctl on an fd that is not open");
  if (!alive(fd)) return fail(ENODEV);
  switch (request) {
    case VIDIOC_QUERYCAP:
      return query_capabilities(*static_cast<v4l2_capability*>(argument));
    case VIDIOC_ENUM_FMT:
      return enumerate_format(*static_cast<v4l2_fmtdesc*>(argument));
    case VIDIOC_S_FMT:
      return apply_format(*static_cast<v4l2_format*>(argument));
    case VIDIOC_G_FMT: {
      auto& format = *static_cast<v4l2_format*>(argument);
      if (format.type != V4L2_BUF_TYPE_VIDEO_CAPTURE)
        return misuse(EINVAL, "G_FMT of a wrong type");
      format.fmt.pix = format_;
      return 0;
    }
    case VIDIOC_G_PARM:
      return stream_parameters(*static_cast<v4l2_streamparm*>(argument), false);
    case VIDIOC_S_PARM:
      return stream_parameters(*static_cast<v4l2_streamparm*>(argument), true);
    case VIDIOC_REQBUFS:
      return request_buffers(*static_cast<v4l2_requestbuffers*>(argument));
    case VIDIOC_QUERYBUF:
      return query_buffer(*static_cast<v4l2_buffer*>(argument));
    case VIDIOC_QBUF:
      return queue_buffer(*static_cast<v4l2_buffer*>(argument));
    case VIDIOC_DQBUF:
      return dequeue_buffer(*static_cast<v4l2_buffer*>(argument));
    case VIDIOC_STREAMON:
      return stream(true);
    case VIDIOC_STREAMOFF:
      return stream(false);
    case VIDIOC_S_CTRL: {
      auto& control = *static_cast<v4l2_control*>(argument);
      if (options_.refused_controls.count(control.id) != 0) return fail(EINVAL);
      controls_[control.id] = control.value;
      control_writes_.emplace_back(control.id, control.value);
      return 0;
    }
    case VIDIOC_G_CTRL: {
      auto& control = *static_cast<v4l2_control*>(argument);
      const auto found = controls_.find(control.id);
      if (found == controls_.end()) return fail(EINVAL);
      control.value = found->second;
      return 0;
    }
    default:
      return fail(ENOTTY);
  }
}

int FakeV4l2Device::query_capabilities(v4l2_capability& capability) const {
  capability = v4l2_capability{};
  copy_name(capability.driver, sizeof capability.driver, "fakecam");
  copy_name(capability.card, sizeof capability.card, "Fake Camera");
  copy_name(capability.bus_info, sizeof capability.bus_info, "fake:0");
  capability.capabilities = options_.capabilities;
  capability.device_caps = options_.device_caps;
  return 0;
}

int FakeV4l2Device::enumerate_format(v4l2_fmtdesc& description) {
  if (description.type != V4L2_BUF_TYPE_VIDEO_CAPTURE) {
    return misuse(EINVAL, "ENUM_FMT of a wrong type");
  }
  if (description.index >= options_.formats.size()) return fail(EINVAL);
  description.pixelformat = options_.formats[description.index];
  description.flags = description.pixelformat == V4L2_PIX_FMT_MJPEG ? V4L2_FMT_FLAG_COMPRESSED : 0U;
  return 0;
}

int FakeV4l2Device::apply_format(v4l2_format& format) {
  if (format.type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return misuse(EINVAL, "S_FMT of a wrong type");
  if (!buffers_.empty() || streaming_) return misuse(EBUSY, "S_FMT with buffers allocated");
  if (options_.refuse_format) return fail(EINVAL);
  // Like real drivers, an unsupported request is adjusted, not refused.
  std::uint32_t pixelformat = format.fmt.pix.pixelformat;
  if (std::find(options_.formats.begin(), options_.formats.end(), pixelformat) ==
      options_.formats.end()) {
    pixelformat = options_.formats.front();
  }
  if (options_.forced_format) pixelformat = *options_.forced_format;
  std::uint32_t width = format.fmt.pix.width;
  std::uint32_t height = format.fmt.pix.height;
  if (options_.forced_size) std::tie(width, height) = *options_.forced_size;
  set_format(width, height, pixelformat);
  format.fmt.pix = format_;
  return 0;
}

int FakeV4l2Device::stream_parameters(v4l2_streamparm& parameters, bool set) {
  if (parameters.type != V4L2_BUF_TYPE_VIDEO_CAPTURE) {
    return misuse(EINVAL, "G/S_PARM of a wrong type");
  }
  if (set) {
    if (!options_.timeperframe_settable) return fail(EINVAL);
    const v4l2_fract asked = parameters.parm.capture.timeperframe;
    if (asked.numerator == 0 || asked.denominator == 0) {
      return misuse(EINVAL, "S_PARM with a zero timeperframe");
    }
    timeperframe_ = options_.forced_timeperframe.value_or(asked);
  }
  parameters.parm.capture = v4l2_captureparm{};
  parameters.parm.capture.capability = options_.timeperframe_settable ? V4L2_CAP_TIMEPERFRAME : 0U;
  parameters.parm.capture.timeperframe = timeperframe_;
  return 0;
}

int FakeV4l2Device::request_buffers(v4l2_requestbuffers& request) {
  if (request.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || request.memory != V4L2_MEMORY_MMAP) {
    return misuse(EINVAL, "REQBUFS of a wrong type or memory");
  }
  if (streaming_) return misuse(EBUSY, "REQBUFS while streaming");
  free_buffers();
  request.count = std::min(request.count, options_.max_buffers);
  for (std::uint32_t index = 0; index < request.count; ++index) {
    auto buffer = std::make_unique<Buffer>();
    buffer->memory.assign(format_.sizeimage, 0);
    buffer->offset = index * kBufferOffsetStep;
    buffers_.push_back(std::move(buffer));
  }
  request.capabilities = V4L2_BUF_CAP_SUPPORTS_MMAP;
  return 0;
}

int FakeV4l2Device::query_buffer(v4l2_buffer& buffer) {
  if (buffer.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buffer.index >= buffers_.size()) {
    return misuse(EINVAL, "QUERYBUF of a buffer that does not exist");
  }
  buffer.memory = V4L2_MEMORY_MMAP;
  buffer.length = static_cast<std::uint32_t>(buffers_[buffer.index]->memory.size());
  buffer.m.offset = buffers_[buffer.index]->offset;
  buffer.flags = options_.timestamp_flags;
  return 0;
}

int FakeV4l2Device::queue_buffer(const v4l2_buffer& buffer) {
  if (buffer.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buffer.memory != V4L2_MEMORY_MMAP ||
      buffer.index >= buffers_.size()) {
    return misuse(EINVAL, "QBUF of a buffer that does not exist");
  }
  if (std::find(queue_.begin(), queue_.end(), buffer.index) != queue_.end()) {
    return misuse(EINVAL, "QBUF of buffer " + std::to_string(buffer.index) + ", already queued");
  }
  queue_.push_back(buffer.index);
  return 0;
}

int FakeV4l2Device::dequeue_buffer(v4l2_buffer& buffer) {
  if (buffer.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buffer.memory != V4L2_MEMORY_MMAP) {
    return misuse(EINVAL, "DQBUF of a wrong type or memory");
  }
  if (!streaming_) return misuse(EINVAL, "DQBUF while not streaming");
  const Step step = front();
  switch (step.event) {
    case FakeEvent::dqbuf_io_error:
      script_.pop_front();
      return fail(EIO);
    case FakeEvent::unplug_at_dqbuf:
      script_.pop_front();
      unplug();
      return fail(ENODEV);
    case FakeEvent::poll_timeout:
    case FakeEvent::poll_interrupted:
    case FakeEvent::unplug_at_poll:
      return fail(EAGAIN);  // nothing captured yet
    case FakeEvent::frame:
      break;
  }
  if (queue_.empty()) return fail(EAGAIN);
  if (!script_.empty()) script_.pop_front();
  const std::uint32_t index = queue_.front();
  queue_.pop_front();
  const std::uint32_t sequence = next_sequence_ + (step.frame.sequence_step - 1);
  next_sequence_ = sequence + 1;
  buffer.index = index;
  fill(*buffers_[index], step.frame, sequence, buffer);
  return 0;
}

void FakeV4l2Device::fill(Buffer& buffer, const FakeFrame& frame, std::uint32_t sequence,
                          v4l2_buffer& out) {
  const int width = static_cast<int>(format_.width);
  const int height = static_cast<int>(format_.height);
  std::vector<std::uint8_t>& memory = buffer.memory;
  // Padding that a stride mistake would show.
  std::fill(memory.begin(), memory.end(), 0xEE);
  std::size_t used = format_.sizeimage;
  if (format_.pixelformat == V4L2_PIX_FMT_GREY || format_.pixelformat == V4L2_PIX_FMT_YUYV) {
    const bool yuyv = format_.pixelformat == V4L2_PIX_FMT_YUYV;
    for (int y = 0; y < height; ++y) {
      std::uint8_t* row = memory.data() + static_cast<std::size_t>(y) * format_.bytesperline;
      for (int x = 0; x < width; ++x) {
        const YuvPixel pixel = card_yuv(x, y, width, height, sequence);
        if (!yuyv) {
          row[x] = pixel.y;
          continue;
        }
        // Y0 U Y1 V: each pair of pixels shares its chroma.
        row[2 * x] = pixel.y;
        row[2 * x + 1] = x % 2 == 0 ? pixel.u : pixel.v;
      }
    }
  } else {
    std::vector<std::uint8_t> jpeg;
    switch (frame.jpeg) {
      case FakeJpeg::good:
        jpeg = encode_jpeg(card_bgr(width, height, sequence));
        break;
      case FakeJpeg::wrong_size:
        jpeg = encode_jpeg(card_bgr(width / 2, height / 2, sequence));
        break;
      case FakeJpeg::truncated:
        jpeg = encode_jpeg(card_bgr(width, height, sequence));
        jpeg.resize(jpeg.size() / 2);
        break;
      case FakeJpeg::garbage:
        // A start marker, then noise.
        jpeg.assign(2000, 0);
        for (std::size_t index = 0; index < jpeg.size(); ++index) {
          jpeg[index] = static_cast<std::uint8_t>((index * 151 + 7) % 251);
        }
        jpeg[0] = 0xFF;
        jpeg[1] = 0xD8;
        jpeg[jpeg.size() - 2] = 0xFF;
        jpeg[jpeg.size() - 1] = 0xD9;
        break;
    }
    std::copy(jpeg.begin(), jpeg.end(), memory.begin());
    used = jpeg.size();
  }
  last_sequence_ = sequence;
  last_timestamp_us_ = kFirstTimestampUs + static_cast<std::int64_t>(sequence) * kFramePeriodUs;
  last_buffer_index_ = out.index;
  out.bytesused = frame.bytes_used.value_or(static_cast<std::uint32_t>(used));
  out.flags = options_.timestamp_flags | (frame.error_flag ? V4L2_BUF_FLAG_ERROR : 0U);
  out.field = V4L2_FIELD_NONE;
  out.sequence = sequence;
  out.timestamp.tv_sec = last_timestamp_us_ / 1'000'000;
  out.timestamp.tv_usec = last_timestamp_us_ % 1'000'000;
  out.length = static_cast<std::uint32_t>(memory.size());
  out.m.offset = buffer.offset;
}

int FakeV4l2Device::stream(bool on) {
  if (on) {
    if (buffers_.empty()) return misuse(EINVAL, "STREAMON without buffers");
    streaming_ = true;
    next_sequence_ = 0;
    return 0;
  }
  streaming_ = false;
  queue_.clear();  // STREAMOFF hands every buffer back
  return 0;
}

void* FakeV4l2Device::mmap(void* /*address*/, std::size_t length_bytes, int protection, int flags,
                           int fd, off_t offset_bytes) {
  if (open_fds_.count(fd) == 0) {
    misuse(EBADF, "mmap of an fd that is not open");
    return MAP_FAILED;
  }
  if (!alive(fd)) {
    fail(ENODEV);
    return MAP_FAILED;
  }
  if ((protection & PROT_READ) == 0 || (flags & MAP_SHARED) == 0) {
    misuse(EINVAL, "mmap without PROT_READ and MAP_SHARED");
    return MAP_FAILED;
  }
  for (const auto& buffer : buffers_) {
    if (buffer->offset != static_cast<std::uint32_t>(offset_bytes)) continue;
    if (length_bytes != buffer->memory.size()) {
      misuse(EINVAL, "mmap of a buffer with the wrong length");
      return MAP_FAILED;
    }
    mappings_[buffer->memory.data()] = length_bytes;
    return buffer->memory.data();
  }
  misuse(EINVAL, "mmap at an offset no buffer has");
  return MAP_FAILED;
}

int FakeV4l2Device::munmap(void* address, std::size_t length_bytes) {
  const auto found = mappings_.find(address);
  if (found == mappings_.end() || found->second != length_bytes) {
    return misuse(EINVAL, "munmap of memory that is not mapped");
  }
  mappings_.erase(found);
  return 0;
}

int FakeV4l2Device::poll(pollfd* fds, nfds_t count, int /*timeout_ms*/) {
  if (count != 1) return misuse(EINVAL, "poll of other than one fd");
  pollfd& descriptor = fds[0];
  descriptor.revents = 0;
  if (open_fds_.count(descriptor.fd) == 0) {
    descriptor.revents = POLLNVAL;
    return 1;
  }
  if (!alive(descriptor.fd)) {
    descriptor.revents = POLLERR | POLLHUP;
    return 1;
  }
  // Like videobuf2: nothing queued and nothing done is an error.
  if (!streaming_ || queue_.empty()) {
    descriptor.revents = POLLERR;
    return 1;
  }
  switch (front().event) {
    case FakeEvent::poll_timeout:
      script_.pop_front();
      return 0;
    case FakeEvent::poll_interrupted:
      script_.pop_front();
      return fail(EINTR);
    case FakeEvent::unplug_at_poll:
      script_.pop_front();
      unplug();
      descriptor.revents = POLLERR | POLLHUP;
      return 1;
    case FakeEvent::frame:
    case FakeEvent::dqbuf_io_error:
    case FakeEvent::unplug_at_dqbuf:
      break;
  }
  descriptor.revents = POLLIN | POLLRDNORM;
  return 1;
}

}  // namespace firetrack::drivers::testing
