#include "firetrack/app/config.hpp"

#include <stdexcept>

#include "firetrack/app/control_section.hpp"
#include "firetrack/config/toml_reader.hpp"

namespace firetrack::app {

namespace {

using config::NumberRange;
using config::TableReader;
using config::TomlDocument;

// Plausibility bounds: generous for any real installation, tight enough to
// catch a unit mistake (millimetres for metres, radians for degrees).
constexpr double kMaxHeightM = 300.0;
constexpr double kMaxLinkM = 10.0;
constexpr double kMaxRadiusM = 500.0;
constexpr long long kMaxImageSidePx = 16384;

void read_robot(TableReader& table, FiretrackConfig& config) {
  auto& robot = config.robot;
  auto& limits = config.limits;
  robot.height_m = table.required_number("height_m", NumberRange::positive(kMaxHeightM));
  robot.link_m = table.required_number("link_m", NumberRange::between(0.0, kMaxLinkM));
  limits.monitoring_radius_m =
      table.required_number("monitoring_radius_m", NumberRange::positive(kMaxRadiusM));
  limits.joint1_min_deg =
      table.number_or("joint1_min_deg", -180.0, NumberRange::between(-720.0, 720.0));
  limits.joint1_max_deg =
      table.number_or("joint1_max_deg", 180.0, NumberRange::between(-720.0, 720.0));
  limits.joint2_min_deg =
      table.number_or("joint2_min_deg", 0.0, NumberRange::between(-90.0, 180.0));
  limits.joint2_max_deg =
      table.number_or("joint2_max_deg", 120.0, NumberRange::between(-90.0, 180.0));
  robot.joint1_zero_offset_deg =
      table.number_or("joint1_zero_offset_deg", 0.0, NumberRange::between(-180.0, 180.0));
  robot.joint2_zero_offset_deg =
      table.number_or("joint2_zero_offset_deg", 0.0, NumberRange::between(-30.0, 30.0));
  if (!(limits.joint1_max_deg > limits.joint1_min_deg)) {
    table.report("joint1_max_deg", "must be greater than joint1_min_deg");
  }
  if (!(limits.joint2_max_deg > limits.joint2_min_deg)) {
    table.report("joint2_max_deg", "must be greater than joint2_min_deg");
  }
  // height_m falls back to 0 when it is itself wrong; then it has been
  // reported already and this check would only echo it.
  if (robot.height_m > 0.0 && robot.link_m >= robot.height_m) {
    table.report("link_m", "must be shorter than height_m: the outlet would reach the ground");
  }
  table.reject_unknown_keys();
}

void read_camera(TableReader& table, FiretrackConfig& config) {
  auto& camera = config.camera;
  camera.width_px = static_cast<int>(table.required_integer("width_px", 16, kMaxImageSidePx));
  camera.height_px = static_cast<int>(table.required_integer("height_px", 16, kMaxImageSidePx));

  const bool paper_form = table.has("focal_length_m") || table.has("linear_resolution_ppi");
  const bool opencv_form = table.has("fx_px") || table.has("fy_px") || table.has("cx_px") ||
                           table.has("cy_px") || table.has("distortion");
  if (paper_form && opencv_form) {
    table.report("",
                 "give the camera either in the paper's form (focal_length_m, "
                 "linear_resolution_ppi) or as OpenCV intrinsics (fx_px, fy_px, cx_px, cy_px, "
                 "distortion), not both");
  } else if (paper_form) {
    geometry::PaperCameraForm paper;
    paper.focal_length_m = table.required_number("focal_length_m", NumberRange::positive(1.0));
    paper.linear_resolution_ppi =
        table.required_number("linear_resolution_ppi", NumberRange::positive(1e6));
    paper.width_px = camera.width_px;
    paper.height_px = camera.height_px;
    camera = geometry::CameraModel::from_paper_form(paper).intrinsics();
  } else if (opencv_form) {
    const NumberRange focal_range = NumberRange::positive(1e6);
    camera.fx_px = table.required_number("fx_px", focal_range);
    camera.fy_px = table.required_number("fy_px", focal_range);
    camera.cx_px =
        table.required_number("cx_px", NumberRange::between(-0.5, camera.width_px - 0.5));
    camera.cy_px =
        table.required_number("cy_px", NumberRange::between(-0.5, camera.height_px - 0.5));
    const std::vector<double> distortion = table.numbers_or("distortion", {0.0, 0.0, 0.0, 0.0, 0.0},
                                                            5, NumberRange::between(-10.0, 10.0));
    if (distortion.size() == 5) {
      camera.distortion = {distortion[0], distortion[1], distortion[2], distortion[3],
                           distortion[4]};
    }
  } else {
    table.report("",
                 "the camera's focal length is missing: give focal_length_m and "
                 "linear_resolution_ppi, or fx_px, fy_px, cx_px and cy_px");
  }

  auto& mount = config.robot.camera_mount;
  const std::vector<double> offset =
      table.numbers_or("mount_offset_m", {0.0, 0.0, 0.0}, 3, NumberRange::between(-2.0, 2.0));
  if (offset.size() == 3) mount.offset_m = {offset[0], offset[1], offset[2]};
  const std::vector<double> rotation =
      table.numbers_or("mount_rotation_deg", {0.0, 0.0, 0.0}, 3, NumberRange::between(-45.0, 45.0));
  if (rotation.size() == 3) {
    mount.roll_deg = rotation[0];
    mount.pitch_deg = rotation[1];
    mount.yaw_deg = rotation[2];
  }
  table.reject_unknown_keys();
}

void read_compensation(TableReader& table, FiretrackConfig& config) {
  config.compensation_breakpoints_deg = table.numbers_or(
      "breakpoints_deg", geometry::ElevationCompensation::default_breakpoints_deg(), 0,
      NumberRange::between(0.0, 180.0));
  config.compensation_slopes = table.required_numbers("slopes", 0, NumberRange::between(-5.0, 5.0));
  if (!config.compensation_slopes.empty()) {
    const auto built = geometry::ElevationCompensation::create(config.compensation_breakpoints_deg,
                                                               config.compensation_slopes);
    if (!built)
      table.report(table.has("breakpoints_deg") ? "breakpoints_deg" : "slopes", built.error());
  }
  table.reject_unknown_keys();
}

void read_jet(TableReader& table, FiretrackConfig& config) {
  auto& jet = config.jet;
  jet.pressure_mpa = table.required_number("pressure_mpa", NumberRange::positive(5.0));
  jet.nozzle_velocity_coefficient =
      table.number_or("nozzle_velocity_coefficient", 0.97, NumberRange::positive(1.0));
  jet.drag_per_m = table.number_or("drag_per_m", 0.012, NumberRange::between(0.0, 1.0));
  table.reject_unknown_keys();
}

FiretrackConfig read_root(TableReader& root, const std::filesystem::path& folder) {
  FiretrackConfig config;
  if (auto robot = root.required_table("robot")) read_robot(*robot, config);
  if (auto camera = root.required_table("camera")) read_camera(*camera, config);
  if (auto compensation = root.required_table("compensation"))
    read_compensation(*compensation, config);
  if (auto jet = root.required_table("jet")) read_jet(*jet, config);
  if (auto vision = root.optional_table("vision")) read_vision(*vision, config.vision);
  if (auto control = root.optional_table("control"))
    read_control(*control, config.control, config.limits);
  if (auto daemon = root.optional_table("daemon"))
    config.daemon = read_daemon_config(*daemon, folder);
  if (auto table = root.optional_table("bms")) config.bms = bms::read_bms_config(*table);
  if (auto table = root.optional_table("liveview")) {
    config.liveview = liveview::read_liveview_config(*table);
  }
  if (auto table = root.optional_table("records")) {
    config.records = records::read_records_config(*table, folder);
  }
  if (auto devices = root.optional_table("devices")) {
    config.devices = read_devices(*devices, folder);
    // The camera must deliver the images the camera model describes.
    const auto& v4l2 = config.devices->v4l2;
    if (v4l2 && config.devices->camera == CameraBackend::v4l2 &&
        (v4l2->width_px != config.camera.width_px || v4l2->height_px != config.camera.height_px)) {
      devices->report("v4l2", "width_px x height_px (" + std::to_string(v4l2->width_px) + "x" +
                                  std::to_string(v4l2->height_px) +
                                  ") must match [camera] width_px x height_px (" +
                                  std::to_string(config.camera.width_px) + "x" +
                                  std::to_string(config.camera.height_px) + ")");
    }
  }
  config.control.flame = config.vision.flame;
  config.control.tracker = config.vision.tracker;
  config.control.jet = config.vision.jet;
  // Rules across keys and sections (a sector of positive width, enough
  // frames to confirm a flame): the control layer's own check.
  for (const std::string& problem : control::validate(config.control)) {
    root.report("control", problem);
  }
  return config;
}

geometry::ElevationCompensation build_compensation(const FiretrackConfig& config) {
  auto built = geometry::ElevationCompensation::create(config.compensation_breakpoints_deg,
                                                       config.compensation_slopes);
  if (!built) throw std::invalid_argument("compensation: " + built.error());
  return built.value();
}

}  // namespace

FiretrackConfig load_config(const std::filesystem::path& path) {
  TomlDocument document = TomlDocument::load(path);
  FiretrackConfig config = config::read_document(
      document, [&](TableReader& root) { return read_root(root, path.parent_path()); });
  config.source = path.string();
  return config;
}

FiretrackConfig parse_config(std::string_view toml_text, std::string source_name) {
  TomlDocument document = TomlDocument::parse(toml_text, source_name);
  FiretrackConfig config = config::read_document(
      document, [](TableReader& root) { return read_root(root, std::filesystem::current_path()); });
  config.source = std::move(source_name);
  return config;
}

GeometryModel::GeometryModel(const FiretrackConfig& config)
    : kinematics(config.robot),
      camera(config.camera),
      localiser(kinematics, camera),
      compensation(build_compensation(config)),
      aim_solver(kinematics, compensation, config.limits),
      jet(kinematics, config.jet) {}

}  // namespace firetrack::app
