#include "firetrack/drivers/v4l2/v4l2_camera.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <thread>

#include "firetrack/common/errno_text.hpp"
#include "firetrack/common/log_throttle.hpp"
#include "frame_converter.hpp"
#include "v4l2_session.hpp"

namespace firetrack::drivers {

namespace {

using namespace std::chrono_literals;
using v4l2_detail::DequeuedBuffer;

constexpr auto kDropLogInterval = 10s;
// A longer wait than any caller means; it keeps the deadline from overflowing.
constexpr hal::Duration kLongestWait = std::chrono::hours(1);

// The conversion follows the filter in front of the sensor, or, while it
// moves, the one asked for: grey through the IR filter, colour without.
bool wants_grey(const hal::FilterStatus& filter) {
  hal::FilterPosition position = filter.position;
  if (position != hal::FilterPosition::ir_in && position != hal::FilterPosition::visible) {
    position = filter.requested;
  }
  return position == hal::FilterPosition::ir_in;
}

// " (3 more since)" after a rate-limited log line, where any were held back.
std::string held_back_note(std::uint64_t held_back) {
  return held_back == 0 ? std::string() : " (" + std::to_string(held_back) + " more since)";
}

std::string_view position_name(hal::FilterPosition position) {
  return position == hal::FilterPosition::ir_in ? "IR" : "visible";
}

}  // namespace

V4l2Camera::V4l2Camera(V4l2CameraConfig config, const hal::FilterSwitch& filter,
                       const hal::Clock& clock, V4l2Syscalls& syscalls)
    : config_(std::move(config)),
      filter_(filter),
      clock_(clock),
      syscalls_(syscalls),
      drop_log_(std::make_unique<LogThrottle>(kDropLogInterval)),
      failure_log_(std::make_unique<LogThrottle>(kDropLogInterval)) {
  open_session();
}

V4l2Camera::~V4l2Camera() { close_session(); }

bool V4l2Camera::open_session() {
  if (const std::vector<std::string> problems = validate(config_); !problems.empty()) {
    std::string message = "camera " + config_.device + " is misconfigured:";
    for (const std::string& problem : problems) message += " " + problem + ";";
    message.pop_back();
    spdlog::error("{}", message);
    const std::lock_guard lock(status_mutex_);
    error_ = message;
    return false;
  }
  auto opened = v4l2_detail::V4l2Session::open(config_, syscalls_);
  if (!opened) {
    spdlog::error("{}", opened.error());
    const std::lock_guard lock(status_mutex_);
    error_ = opened.error();
    return false;
  }
  session_ = std::move(opened.value());
  const V4l2StreamInfo& info = session_->info();
  converter_ = std::make_unique<v4l2_detail::FrameConverter>(config_.pixel_format, info.width_px,
                                                             info.height_px, info.bytes_per_line);
  // A replugged camera starts from its defaults: set the profile again.
  profile_applied_for_ = hal::FilterPosition::unknown;
  last_kernel_sequence_.reset();
  spdlog::info("{}: streaming {}x{} {} at {:.3g} fps in {} buffers ('{}', driver {})",
               session_->label(), info.width_px, info.height_px, info.fourcc, info.fps,
               info.buffer_count, info.card, info.driver);
  const std::lock_guard lock(status_mutex_);
  stream_info_ = info;
  ++stats_.opens;
  return true;
}

void V4l2Camera::close_session() {
  held_buffer_.reset();  // its memory goes with the session
  converter_.reset();
  session_.reset();
  const std::lock_guard lock(status_mutex_);
  stream_info_.reset();
}

bool V4l2Camera::reopen() {
  close_session();
  return open_session();
}

bool V4l2Camera::is_open() const {
  const std::lock_guard lock(status_mutex_);
  return stream_info_.has_value();
}

std::string V4l2Camera::error() const {
  const std::lock_guard lock(status_mutex_);
  return error_;
}

V4l2CameraStats V4l2Camera::stats() const {
  const std::lock_guard lock(status_mutex_);
  return stats_;
}

std::optional<V4l2StreamInfo> V4l2Camera::stream_info() const {
  const std::lock_guard lock(status_mutex_);
  return stream_info_;
}

void V4l2Camera::count(std::uint64_t V4l2CameraStats::*counter, std::uint64_t amount) {
  const std::lock_guard lock(status_mutex_);
  stats_.*counter += amount;
}

hal::CameraResult V4l2Camera::fail(const std::string& message, bool device_lost) {
  if (auto held_back = failure_log_->allow(clock_.now())) {
    spdlog::error("{}{}", message, held_back_note(*held_back));
  }
  if (device_lost) close_session();
  const std::lock_guard lock(status_mutex_);
  error_ = message;
  ++stats_.failures;
  return hal::CameraResult::failed;
}

hal::CameraResult V4l2Camera::wait_for_frame(hal::Duration timeout, hal::Frame& frame) {
  // Nothing below is meant to throw; should it, the control cycle still
  // gets a result and the fault record a reason.
  try {
    return wait_unguarded(timeout, frame);
  } catch (const std::exception& error) {
    return fail("camera " + config_.device + ": unexpected error: " + error.what(), true);
  }
}

hal::CameraResult V4l2Camera::wait_unguarded(hal::Duration timeout, hal::Frame& frame) {
  if (!session_) {
    // Closed after a loss (or never opened): the reason stays in error().
    // The caller's wait still passes, so that a loop paced by the camera
    // does not spin while it is gone: a real sleep, whatever the clock.
    std::this_thread::sleep_for(std::clamp(timeout, hal::Duration::zero(), kLongestWait));
    const std::lock_guard lock(status_mutex_);
    ++stats_.failures;
    if (error_.empty()) error_ = "camera " + config_.device + " is not open";
    return hal::CameraResult::failed;
  }
  if (!release_held_buffer()) return hal::CameraResult::failed;
  apply_profile_if_requested_changed();
  if (!session_) return hal::CameraResult::failed;

  const hal::Timestamp deadline =
      clock_.now() + std::clamp(timeout, hal::Duration::zero(), kLongestWait);
  for (bool first = true;; first = false) {
    // Dropped frames use up the caller's time, not more.
    if (!first && clock_.now() >= deadline) {
      count(&V4l2CameraStats::timeouts);
      return hal::CameraResult::timeout;
    }
    auto polled = session_->wait_readable(deadline, clock_);
    if (!polled) return fail(polled.error().message, polled.error().device_lost);
    if (!polled->ready) {
      count(&V4l2CameraStats::timeouts);
      return hal::CameraResult::timeout;
    }
    auto dequeued = session_->dequeue(polled->error_events);
    if (!dequeued) return fail(dequeued.error().message, dequeued.error().device_lost);
    if (!dequeued.value()) continue;  // woken, but nothing ready after all
    switch (take_buffer(*dequeued.value(), frame)) {
      case Outcome::delivered:
        return hal::CameraResult::frame;
      case Outcome::failed:
        return hal::CameraResult::failed;
      case Outcome::dropped:
        break;
    }
  }
}

bool V4l2Camera::release_held_buffer() {
  if (!held_buffer_) return true;
  const std::uint32_t index = *held_buffer_;
  held_buffer_.reset();
  if (auto error = session_->requeue(index)) {
    fail(error->message, error->device_lost);
    return false;
  }
  return true;
}

void V4l2Camera::apply_profile_if_requested_changed() {
  const hal::FilterPosition requested = filter_.status().requested;
  if (requested == profile_applied_for_) return;
  if (requested != hal::FilterPosition::ir_in && requested != hal::FilterPosition::visible) return;
  profile_applied_for_ = requested;
  const V4l2ControlProfile& profile =
      requested == hal::FilterPosition::ir_in ? config_.ir_controls : config_.visible_controls;
  std::size_t applied = 0;
  for (const V4l2ControlSetting& setting : profile) {
    std::int32_t value = setting.value;
    const int error_number = session_->set_control(setting.id, value);
    if (error_number == ENODEV) {
      fail(session_->label() + ": VIDIOC_S_CTRL " + setting.name +
               " failed: " + errno_text(error_number),
           true);
      return;
    }
    if (error_number != 0) {
      // A control the camera lacks or refuses costs image quality, not the
      // camera: counted, logged once, and the others still applied.
      count(&V4l2CameraStats::controls_refused);
      if (refusals_logged_.insert(setting.id).second) {
        spdlog::warn("{}: control {} = {} (id 0x{:08x}) refused: {}; carrying on without it",
                     session_->label(), setting.name, setting.value, setting.id,
                     errno_text(error_number));
      }
      continue;
    }
    ++applied;
    if (value != setting.value && adjustments_logged_.insert(setting.id).second) {
      spdlog::info("{}: control {} set to {}, not the configured {}", session_->label(),
                   setting.name, value, setting.value);
    }
  }
  if (!profile.empty()) {
    spdlog::info("{}: {} profile: {} of {} controls applied", session_->label(),
                 position_name(requested), applied, profile.size());
  }
}

std::uint64_t V4l2Camera::track_sequence(std::uint32_t kernel_sequence) {
  std::uint32_t advance = 1;
  if (last_kernel_sequence_) {
    // Unsigned difference: right across the 32-bit wrap. 0 (a driver that
    // does not count) and steps back are taken as the next frame.
    const std::uint32_t step = kernel_sequence - *last_kernel_sequence_;
    if (step > 1 && step < 0x80000000U) {
      advance = step;
      count(&V4l2CameraStats::frames_dropped, step - 1);
      if (auto held_back = drop_log_->allow(clock_.now())) {
        spdlog::warn("{}: {} frames dropped before sequence {}{}", session_->label(), step - 1,
                     kernel_sequence, held_back_note(*held_back));
      }
    }
  }
  last_kernel_sequence_ = kernel_sequence;
  // Continuous across reopens, so that the control code sees one stream.
  const std::uint64_t sequence =
      last_frame_sequence_ ? *last_frame_sequence_ + advance : kernel_sequence;
  last_frame_sequence_ = sequence;
  return sequence;
}

hal::Timestamp V4l2Camera::capture_time(const DequeuedBuffer& buffer) {
  if (buffer.monotonic_timestamp && buffer.timestamp_ns > 0) {
    return hal::Timestamp(hal::Duration(buffer.timestamp_ns));
  }
  if (!clock_fallback_logged_) {
    clock_fallback_logged_ = true;
    spdlog::warn(
        "{}: buffers carry no monotonic timestamp (flags 0x{:08x}); frames are stamped "
        "when dequeued instead, later than their exposure",
        session_->label(), buffer.flags);
  }
  return clock_.now();
}

V4l2Camera::Outcome V4l2Camera::drop(const DequeuedBuffer& buffer,
                                     std::uint64_t V4l2CameraStats::*counter,
                                     const std::string& problem) {
  count(counter);
  if (auto held_back = drop_log_->allow(clock_.now())) {
    spdlog::warn("{}: frame {} dropped: {}{}", session_->label(), buffer.sequence, problem,
                 held_back_note(*held_back));
  }
  if (auto error = session_->requeue(buffer.index)) {
    fail(error->message, error->device_lost);
    return Outcome::failed;
  }
  return Outcome::dropped;
}

V4l2Camera::Outcome V4l2Camera::take_buffer(const DequeuedBuffer& buffer, hal::Frame& frame) {
  // Where the filter was when the frame came off the sensor.
  const hal::FilterStatus filter = filter_.status();
  const std::uint64_t sequence = track_sequence(buffer.sequence);
  if (buffer.error_flagged) {
    return drop(buffer, &V4l2CameraStats::frames_error_flagged,
                "the device flagged it (V4L2_BUF_FLAG_ERROR)");
  }
  const std::size_t length = session_->buffer_length(buffer.index);
  if (buffer.bytes_used > length) {
    return drop(buffer, &V4l2CameraStats::frames_corrupt,
                "bytesused " + std::to_string(buffer.bytes_used) + " exceeds its buffer of " +
                    std::to_string(length) + " bytes");
  }
  const v4l2_detail::Conversion converted = converter_->convert(
      session_->buffer_data(buffer.index), buffer.bytes_used, wants_grey(filter));
  if (converted.status == v4l2_detail::ConversionStatus::short_buffer) {
    return drop(buffer, &V4l2CameraStats::frames_short, converted.problem);
  }
  if (converted.status == v4l2_detail::ConversionStatus::corrupt) {
    return drop(buffer, &V4l2CameraStats::frames_corrupt, converted.problem);
  }
  if (converted.copied) {
    // The pixels are ours now: the device gets its buffer back at once.
    if (auto error = session_->requeue(buffer.index)) {
      fail(error->message, error->device_lost);
      return Outcome::failed;
    }
  } else {
    held_buffer_ = buffer.index;  // handed out from the mmap buffer until the next call
  }
  const V4l2StreamInfo& info = session_->info();
  frame.data = converted.data;
  frame.width_px = info.width_px;
  frame.height_px = info.height_px;
  frame.stride_bytes = converted.stride_bytes;
  frame.format = converted.format;
  frame.captured = capture_time(buffer);
  frame.sequence = sequence;
  frame.filter = filter.position;
  count(&V4l2CameraStats::frames_delivered);
  return Outcome::delivered;
}

}  // namespace firetrack::drivers
