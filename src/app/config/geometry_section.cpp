#include "firetrack/app/config/geometry_section.hpp"

#include "firetrack/app/calibration/compensation_messages.hpp"
#include "firetrack/config/read_keys.hpp"

namespace firetrack::app {

namespace {

using config::Keys;
using config::NumberRange;
using geometry::AimLimits;
using geometry::RobotGeometry;

// Plausibility bounds: generous for any real installation, tight enough to
// catch a unit mistake (millimetres for metres, radians for degrees).
constexpr double kMaxHeightM = 300.0;
constexpr double kMaxLinkM = 10.0;
constexpr double kMaxRadiusM = 500.0;
constexpr long long kMaxImageSidePx = 16384;

Keys<RobotGeometry> robot_geometry_keys() {
  return {
      config::number("height_m", &RobotGeometry::height_m, NumberRange::positive(kMaxHeightM), "m",
                     "H: height of joint 2's axis above the ground")
          .required(),
      config::number("link_m", &RobotGeometry::link_m, NumberRange::between(0.0, kMaxLinkM), "m",
                     "L: joint 2's axis to the outlet and the camera's optical centre")
          .required(),
      config::number("joint1_zero_offset_deg", &RobotGeometry::joint1_zero_offset_deg,
                     NumberRange::between(-180.0, 180.0), "deg",
                     "installation zero error: geometric angle = joint angle + offset"),
      config::number("joint2_zero_offset_deg", &RobotGeometry::joint2_zero_offset_deg,
                     NumberRange::between(-30.0, 30.0), "deg", "the same for joint 2"),
  };
}

Keys<AimLimits> limit_keys() {
  const NumberRange joint1 = NumberRange::between(-720.0, 720.0);
  const NumberRange joint2 = NumberRange::between(-90.0, 180.0);
  return {
      config::number("monitoring_radius_m", &AimLimits::monitoring_radius_m,
                     NumberRange::positive(kMaxRadiusM), "m",
                     "fires farther from the point below the robot are reported, never sprayed")
          .required(),
      config::number("joint1_min_deg", &AimLimits::joint1_min_deg, joint1, "deg",
                     "joint 1's mechanical limit (azimuth, the joint's own angle)"),
      config::number("joint1_max_deg", &AimLimits::joint1_max_deg, joint1, "deg",
                     "its other limit"),
      config::number("joint2_min_deg", &AimLimits::joint2_min_deg, joint2, "deg",
                     "joint 2's mechanical limit (from straight down)"),
      config::number("joint2_max_deg", &AimLimits::joint2_max_deg, joint2, "deg",
                     "its other limit"),
  };
}

Keys<FiretrackConfig> camera_keys() {
  const auto vector3 = [](std::string key, auto get, auto set, NumberRange range, std::string unit,
                          std::string doc) {
    return config::numbers<FiretrackConfig>(std::move(key), get, set, 3, range, std::move(unit),
                                            std::move(doc));
  };
  return {
      config::integer<FiretrackConfig>(
          "width_px",
          [](const FiretrackConfig& config) -> std::optional<long long> {
            return config.camera.width_px;
          },
          [](FiretrackConfig& config, long long value) {
            config.camera.width_px = static_cast<int>(value);
          },
          16, kMaxImageSidePx, "px", "image width")
          .required(),
      config::integer<FiretrackConfig>(
          "height_px",
          [](const FiretrackConfig& config) -> std::optional<long long> {
            return config.camera.height_px;
          },
          [](FiretrackConfig& config, long long value) {
            config.camera.height_px = static_cast<int>(value);
          },
          16, kMaxImageSidePx, "px", "image height")
          .required(),
      vector3(
          "mount_offset_m",
          [](const FiretrackConfig& config) {
            const Eigen::Vector3d& offset = config.robot.camera_mount.offset_m;
            return std::vector<double>{offset.x(), offset.y(), offset.z()};
          },
          [](FiretrackConfig& config, const std::vector<double>& offset) {
            config.robot.camera_mount.offset_m = {offset[0], offset[1], offset[2]};
          },
          NumberRange::between(-2.0, 2.0), "m",
          "optical centre in the nozzle frame (x right, y toward the robot and down, z along "
          "the jet)"),
      vector3(
          "mount_rotation_deg",
          [](const FiretrackConfig& config) {
            const geometry::CameraMount& mount = config.robot.camera_mount;
            return std::vector<double>{mount.roll_deg, mount.pitch_deg, mount.yaw_deg};
          },
          [](FiretrackConfig& config, const std::vector<double>& rotation) {
            geometry::CameraMount& mount = config.robot.camera_mount;
            mount.roll_deg = rotation[0];
            mount.pitch_deg = rotation[1];
            mount.yaw_deg = rotation[2];
          },
          NumberRange::between(-45.0, 45.0), "deg",
          "camera against the nozzle: roll, pitch (positive looks higher), yaw (positive looks "
          "right)"),
  };
}

Keys<FiretrackConfig> compensation_keys() {
  return {
      config::numbers("breakpoints_deg", &FiretrackConfig::compensation_breakpoints_deg, 0,
                      NumberRange::between(0.0, 180.0), "deg",
                      "eq 9's breakpoints of the line-of-sight elevation (the paper's)"),
      config::numbers("slopes", &FiretrackConfig::compensation_slopes, 0,
                      NumberRange::between(-5.0, 5.0), "deg/deg",
                      "one slope fewer than breakpoints: compensation per degree of line of sight")
          .required(),
  };
}

Keys<geometry::JetParameters> jet_keys() {
  using Jet = geometry::JetParameters;
  return {
      config::number("pressure_mpa", &Jet::pressure_mpa, NumberRange::positive(5.0), "MPa",
                     "gauge pressure at the nozzle")
          .required(),
      config::number("nozzle_velocity_coefficient", &Jet::nozzle_velocity_coefficient,
                     NumberRange::positive(1.0), "",
                     "exit speed over Bernoulli's ideal sqrt(2 p / rho)"),
      config::number("drag_per_m", &Jet::drag_per_m, NumberRange::between(0.0, 1.0), "1/m",
                     "effective quadratic air drag of the breaking jet"),
  };
}

template <typename Struct>
Keys<FiretrackConfig> joined(Keys<FiretrackConfig> keys, const Keys<Struct>& more,
                             Struct FiretrackConfig::*member) {
  const Keys<FiretrackConfig> lifted = config::lift<FiretrackConfig, Struct>(more, member);
  keys.insert(keys.end(), lifted.begin(), lifted.end());
  return keys;
}

}  // namespace

const config::Tables<FiretrackConfig>& geometry_tables() {
  static const config::Tables<FiretrackConfig> tables = [] {
    const std::string doc = "docs/configuration.md";
    config::Tables<FiretrackConfig> made{
        {"robot", doc,
         joined(config::lift<FiretrackConfig, RobotGeometry>(robot_geometry_keys(),
                                                             &FiretrackConfig::robot),
                limit_keys(), &FiretrackConfig::limits),
         true},
        {"camera", doc, camera_keys(), true},
        {"compensation", doc, compensation_keys(), true},
        config::table<FiretrackConfig>("jet", doc, jet_keys(), &FiretrackConfig::jet),
    };
    made.back().required = true;
    return made;
  }();
  return tables;
}

const config::Keys<geometry::PaperCameraForm>& paper_camera_keys() {
  using Paper = geometry::PaperCameraForm;
  static const Keys<Paper> keys{
      config::number("focal_length_m", &Paper::focal_length_m, NumberRange::positive(1.0), "m",
                     "the paper's form (eq 2): the lens's focal length")
          .required(),
      config::number("linear_resolution_ppi", &Paper::linear_resolution_ppi,
                     NumberRange::positive(1e6), "pixels/inch",
                     "and the sensor's linear resolution (one pixel = 0.0254 / ppi m)")
          .required(),
  };
  return keys;
}

const config::Keys<geometry::CameraIntrinsics>& opencv_camera_keys() {
  using Intrinsics = geometry::CameraIntrinsics;
  const NumberRange focal = NumberRange::positive(1e6);
  // The principal point's range depends on the image size: checked below.
  const NumberRange principal = NumberRange::between(-0.5, kMaxImageSidePx - 0.5);
  static const Keys<Intrinsics> keys{
      config::number("fx_px", &Intrinsics::fx_px, focal, "px",
                     "or OpenCV's intrinsics (firetrack-calibrate): focal length in x")
          .required(),
      config::number("fy_px", &Intrinsics::fy_px, focal, "px", "focal length in y").required(),
      config::number("cx_px", &Intrinsics::cx_px, principal, "px", "principal point, x").required(),
      config::number("cy_px", &Intrinsics::cy_px, principal, "px", "principal point, y").required(),
      config::numbers<Intrinsics>(
          "distortion",
          [](const Intrinsics& camera) {
            const geometry::Distortion& d = camera.distortion;
            return std::vector<double>{d.k1, d.k2, d.p1, d.p2, d.k3};
          },
          [](Intrinsics& camera, const std::vector<double>& d) {
            camera.distortion = {d[0], d[1], d[2], d[3], d[4]};
          },
          5, NumberRange::between(-10.0, 10.0), "", "k1, k2, p1, p2, k3"),
  };
  return keys;
}

void read_camera_form_section(config::TableReader& camera, FiretrackConfig& config) {
  const bool paper_form = camera.has("focal_length_m") || camera.has("linear_resolution_ppi");
  const bool opencv_form = camera.has("fx_px") || camera.has("fy_px") || camera.has("cx_px") ||
                           camera.has("cy_px") || camera.has("distortion");
  if (paper_form && opencv_form) {
    camera.report("",
                  "give the camera either in the paper's form (focal_length_m, "
                  "linear_resolution_ppi) or as OpenCV intrinsics (fx_px, fy_px, cx_px, cy_px, "
                  "distortion), not both");
  } else if (paper_form) {
    geometry::PaperCameraForm paper;
    config::read_keys(camera, paper_camera_keys(), paper);
    paper.width_px = config.camera.width_px;
    paper.height_px = config.camera.height_px;
    if (paper.focal_length_m > 0.0 && paper.linear_resolution_ppi > 0.0) {
      config.camera = geometry::CameraModel::from_paper_form(paper).intrinsics();
    }
  } else if (opencv_form) {
    config::read_keys(camera, opencv_camera_keys(), config.camera);
    const auto inside = [&camera](const char* key, double value, int side_px) {
      const NumberRange range = NumberRange::between(-0.5, side_px - 0.5);
      if (camera.has(key) && !camera.has_issue(key) && !range.contains(value)) {
        camera.report(key,
                      "must be " + range.describe() + " (got " + NumberRange::format(value) + ")");
      }
    };
    inside("cx_px", config.camera.cx_px, config.camera.width_px);
    inside("cy_px", config.camera.cy_px, config.camera.height_px);
  } else {
    camera.report("",
                  "the camera's focal length is missing: give focal_length_m and "
                  "linear_resolution_ppi, or fx_px, fy_px, cx_px and cy_px");
  }
}

std::vector<config::KeyProblem> validate_geometry(const FiretrackConfig& config) {
  std::vector<config::KeyProblem> problems = config::check_tables(geometry_tables(), config);
  const AimLimits& limits = config.limits;
  if (!(limits.joint1_max_deg > limits.joint1_min_deg)) {
    problems.push_back({"robot.joint1_max_deg", "must be greater than joint1_min_deg"});
  }
  if (!(limits.joint2_max_deg > limits.joint2_min_deg)) {
    problems.push_back({"robot.joint2_max_deg", "must be greater than joint2_min_deg"});
  }
  // A height that was itself wrong is left at 0 and reported already.
  if (config.robot.height_m > 0.0 && config.robot.link_m >= config.robot.height_m) {
    problems.push_back(
        {"robot.link_m", "must be shorter than height_m: the outlet would reach the ground"});
  }
  if (!config.compensation_slopes.empty()) {
    const auto built = geometry::ElevationCompensation::create(config.compensation_breakpoints_deg,
                                                               config.compensation_slopes);
    // Breakpoints left at the default are not what is wrong: the slopes are.
    const bool default_breakpoints = config.compensation_breakpoints_deg ==
                                     geometry::ElevationCompensation::default_breakpoints_deg();
    if (!built) {
      problems.push_back(
          {default_breakpoints ? "compensation.slopes" : "compensation.breakpoints_deg",
           describe(built.error())});
    }
  }
  return problems;
}

}  // namespace firetrack::app
