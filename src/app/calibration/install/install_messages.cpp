// The installation fit's refusals in words, each saying what the set lacks
// and what to survey or sight next.

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <variant>

#include "firetrack/app/calibration/install.hpp"

namespace firetrack::app {
namespace {

namespace refusal = geometry::install_refusal;

// Three significant figures: enough to compare with a limit.
std::string number_text(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

const char* unit_of(geometry::InstallParameter parameter) {
  return parameter == geometry::InstallParameter::height ? " m" : " deg";
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

struct Describe {
  std::string operator()(const refusal::NoObservations&) const { return "no observations"; }
  std::string operator()(const refusal::TooFewMarkers& r) const {
    return "only " + std::to_string(r.distinct_markers) +
           " distinct marker(s): at least 3, not all on one line, are needed";
  }
  std::string operator()(const refusal::TooFewResiduals& r) const {
    return std::to_string(r.observations) + " observations give " +
           std::to_string(2 * r.observations) + " residuals for " + std::to_string(r.unknowns) +
           " unknowns: sight the markers at more joint angles";
  }
  std::string operator()(const refusal::MarkersCollinear& r) const {
    return "the " + std::to_string(r.markers) + " markers lie on one line (spread across it " +
           number_text(r.spread_across_m) +
           " m): the rotation about that line cannot be determined; survey markers off the line";
  }
  std::string operator()(const refusal::SinglePose&) const {
    return "every observation was taken at one pair of joint angles: the joints' zero offsets "
           "cannot be told from the camera's mounting rotation; sight the markers at several "
           "theta1 and theta2";
  }
  std::string operator()(const refusal::NoiseNotPositive& r) const {
    return "the assumed pixel noise (" + number_text(r.pixel_noise_px) +
           " px) and the RMS limit (" + number_text(r.max_rms_px) + " px) must be positive";
  }
  std::string operator()(const refusal::NotDetermined& r) const {
    const char* unit = unit_of(r.parameter);
    std::string text =
        std::string(geometry::install_parameter_name(r.parameter)) +
        " cannot be determined from these observations: its standard deviation at " +
        number_text(r.pixel_noise_px) + " px noise would be " +
        (std::isfinite(r.standard_deviation) ? number_text(r.standard_deviation) + unit
                                             : std::string("unbounded")) +
        " (limit " + number_text(r.limit) + unit + ")";
    if (r.trades_off_with) {
      text += "; it trades off against " +
              std::string(geometry::install_parameter_name(*r.trades_off_with)) + " (correlation " +
              number_text(r.correlation) + ")";
    }
    return text +
           ". Add markers at other ranges and azimuths and sightings at other joint angles, or "
           "hold one of them at its believed value";
  }
  std::string operator()(const refusal::MarkerBehindCamera& r) const {
    return "marker " + r.marker + " lies behind the camera at theta1 " +
           number_text(r.joints.theta1_deg) + " deg, theta2 " + number_text(r.joints.theta2_deg) +
           " deg with the believed geometry: check its coordinates and joint angles";
  }
  std::string operator()(const refusal::MarkerAtViewEdge&) const {
    return "a marker lies at the edge of the camera's view: check the sightings";
  }
  std::string operator()(const refusal::DidNotConverge& r) const {
    return "the fit did not settle in " + std::to_string(r.iterations) +
           " iterations: check the believed geometry and the sightings";
  }
  std::string operator()(const refusal::ResidualsTooLarge& r) const {
    std::string why;
    if (!r.suspects.empty()) {
      why = "; without marker " + joined(r.suspects) + " the rest fit within " +
            number_text(r.max_rms_px) + " px RMS: suspect " +
            (r.suspects.size() == 1 ? "it" : "one of them");
    } else {
      std::vector<std::string> worst;
      for (const auto& marker : r.worst) {
        worst.push_back(marker.marker + " " + number_text(marker.rms_px) + " px");
      }
      why = "; worst markers: " + joined(worst);
    }
    return "RMS residual " + number_text(r.rms_px) + " px exceeds " + number_text(r.max_rms_px) +
           " px" + why +
           " (check the survey, the identification in the image and the joint angles recorded)";
  }
};

std::string fixed4(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4f", value);
  return buffer;
}

}  // namespace

std::string describe(const geometry::InstallRefusal& refusal) {
  return std::visit(Describe{}, refusal);
}

std::string install_config_fragment(const geometry::RobotGeometry& robot) {
  const auto& mount = robot.camera_mount;
  return "[robot]\nheight_m = " + fixed4(robot.height_m) +
         "\njoint1_zero_offset_deg = " + fixed4(robot.joint1_zero_offset_deg) +
         "\njoint2_zero_offset_deg = " + fixed4(robot.joint2_zero_offset_deg) +
         "\n\n[camera]\nmount_rotation_deg = [" + fixed4(mount.roll_deg) + ", " +
         fixed4(mount.pitch_deg) + ", " + fixed4(mount.yaw_deg) + "]   # roll, pitch, yaw\n";
}

}  // namespace firetrack::app
