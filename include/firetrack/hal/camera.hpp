#pragma once
// The camera: frames with their capture time, sequence number and which
// filter was in front of the sensor while they were exposed.

#include <cstdint>
#include <string>

#include "firetrack/hal/clock.hpp"
#include "firetrack/hal/filter_switch.hpp"

namespace firetrack::hal {

enum class PixelFormat { grey8, bgr8 };

// A view of one frame's pixels. The memory belongs to the camera and stays
// valid until the next call to wait_for_frame (drivers hand out their mmap
// buffers without copying).
struct Frame {
  const std::uint8_t* data = nullptr;
  int width_px = 0;
  int height_px = 0;
  int stride_bytes = 0;
  PixelFormat format = PixelFormat::grey8;
  // The device's capture time, on the monotonic clock (V4L2's buffer
  // timestamp: for UVC cameras the start of the frame's exposure).
  Timestamp captured;
  std::uint64_t sequence = 0;  // consecutive; a gap is a dropped frame
  // The filter position the camera believes was in during the exposure.
  // The control code trusts only frames captured after the filter's last
  // move completed (FilterStatus::settled_at), not this field alone.
  FilterPosition filter = FilterPosition::unknown;
};

enum class CameraResult {
  frame,    // a new frame is available
  timeout,  // none arrived within the timeout: the caller decides when that is a stall
  failed,   // the device reported an error (see error()); it may recover on reopen
};

class Camera {
 public:
  virtual ~Camera() = default;
  // Waits at most `timeout` for the next frame. This is what paces the
  // control loop: on the daemon it polls the device, in the simulator it
  // advances the virtual clock.
  virtual CameraResult wait_for_frame(Duration timeout, Frame& frame) = 0;
  // Why the last call failed, for the fault record.
  virtual std::string error() const = 0;
  // Closes and opens the device again (after it was unplugged, say);
  // false where it still cannot be opened, or where the camera has nothing
  // to reopen.
  virtual bool reopen() { return false; }
};

}  // namespace firetrack::hal
