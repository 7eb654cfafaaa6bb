#pragma once
// status.json: the state, joints, inputs and outputs, the fires and the
// landing points for the map, and the last incident's timeline, built on
// the encoder's thread from a cycle copy.

#include <Eigen/Core>
#include <deque>
#include <nlohmann/json.hpp>
#include <optional>

#include "cycle_copy.hpp"
#include "firetrack/app/config/config.hpp"

namespace firetrack::app::liveview {

// What the map needs of the installation, from the configuration.
struct SiteView {
  double monitoring_radius_m = 0.0;
  // The scan's azimuth sector, geometric (atan2(y, x)), degrees.
  double scan_azimuth_min_deg = -180.0;
  double scan_azimuth_max_deg = 180.0;
  // Geometric azimuth = joint 1 angle + this, degrees.
  double azimuth_zero_offset_deg = 0.0;
};

SiteView site_view(const FiretrackConfig& config);

// The landing points kept for the map: the recent ones of this incident.
inline constexpr std::size_t kLandingHistory = 300;

class StatusDocument {
 public:
  explicit StatusDocument(SiteView site) : site_(site) {}

  // Keeps the timeline and the landing history between copies: the
  // timeline is rebuilt only when the copy says it changed, and the
  // history starts again with each incident.
  nlohmann::json build(const CycleCopy& copy);

 private:
  void update_timeline(const CycleCopy& copy);
  void update_landings(const CycleCopy& copy);

  SiteView site_;
  nlohmann::json timeline_ = nlohmann::json::array();
  std::optional<hal::Timestamp> incident_began_;
  std::deque<Eigen::Vector2d> landings_m_;
};

}  // namespace firetrack::app::liveview
