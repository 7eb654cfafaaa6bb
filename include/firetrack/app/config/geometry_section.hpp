#pragma once
// The geometry's tables of the configuration: [robot], [camera],
// [compensation] and [jet], their keys described once, and the rules
// across them.

#include <vector>

#include "firetrack/app/config/config.hpp"
#include "firetrack/config/config_keys.hpp"
#include "firetrack/config/toml_reader.hpp"

namespace firetrack::app {

// The plain keys of the four tables, as keys of FiretrackConfig.
const config::Tables<FiretrackConfig>& geometry_tables();

// The camera's lens, in one of two forms: the paper's (focal length and
// the sensor's linear resolution) or OpenCV's intrinsics.
const config::Keys<geometry::PaperCameraForm>& paper_camera_keys();
const config::Keys<geometry::CameraIntrinsics>& opencv_camera_keys();

// Reads the lens from the [camera] table, in whichever form it is given
// (and says so where it is both, or neither), into config.camera.
void read_camera_form_section(config::TableReader& camera, FiretrackConfig& config);

// The rules across the geometry's keys (joint limits in order, the link
// shorter than the height, breakpoints and slopes that make a
// compensation), each at its key from the document's root.
std::vector<config::KeyProblem> validate_geometry(const FiretrackConfig& config);

}  // namespace firetrack::app
