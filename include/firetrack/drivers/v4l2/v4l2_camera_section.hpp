#pragma once
// The reader of the camera's table ([devices.v4l2]).

#include "firetrack/config/toml_reader.hpp"
#include "firetrack/drivers/v4l2/v4l2_camera_config.hpp"

namespace firetrack::drivers {

// Reads the camera's table (device, pixel_format, width_px, height_px, fps,
// buffer_count, [ir_controls], [visible_controls]); every problem is
// recorded in the table's document at its key, unknown keys included.
V4l2CameraConfig read_v4l2_camera_section(config::TableReader& table);

}  // namespace firetrack::drivers
