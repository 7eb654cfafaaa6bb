#pragma once
// One simulated incident: the controller (what runs on the robot) against
// the simulated world, on a virtual clock, with the figures that tell
// whether it did its job, taken from the world's truth.

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "firetrack/app/config/config.hpp"
#include "firetrack/control/aim_map.hpp"
#include "firetrack/control/control_config.hpp"
#include "firetrack/control/mission.hpp"
#include "firetrack/geometry/jet_fit.hpp"
#include "firetrack/harness/landing_measurement.hpp"
#include "firetrack/sim/scenario.hpp"

namespace firetrack::harness {

struct FireReport {
  Eigen::Vector2d truth_m = Eigen::Vector2d::Zero();
  bool inside_radius = true;
  std::optional<Eigen::Vector2d> estimate_m;
  std::optional<double> localisation_error_m;
  std::optional<double> detected_s;
  std::optional<double> water_on_target_s;
  std::optional<double> first_landing_error_m;
  // Landing errors are of the aim: each landing less the spray pattern's
  // offset it was aimed with (a sweep on a large fire's rim on purpose),
  // against the fire's centre; but only where that offset aimed inside the
  // fire's true burning area (the controller's estimate plus the offset,
  // against the world's fire as it was then): an offset that aimed off the
  // fire counts as error. The final window's mean reported offset beside
  // it, and the share of its landings whose offset aimed off the fire.
  std::optional<double> final_landing_error_m;
  std::optional<double> final_spray_offset_m;
  std::optional<double> final_offset_outside_share;
  std::optional<double> on_target_fraction;
  std::optional<double> extinguished_s;
  // When the valve first opened with the controller aiming at it.
  std::optional<double> first_water_s;
  // The controller marked it beyond its jet's reach ([control.reach]), and when.
  bool out_of_reach = false;
  std::optional<double> out_of_reach_s;
};

struct FaultReport {
  std::string kind;
  double at_s = 0.0;
  std::optional<double> safe_s;  // from the injection to the safe state, first reached
  // From the injection to the start of the safe state that lasted to the
  // end of the run (none where the run ended outside it): equal to safe_s
  // where the world never left it; and to that safe state with both joints
  // standing still (true speed below sim::SimWorld::kStillDps).
  std::optional<double> safe_to_end_s;
  std::optional<double> still_to_end_s;
  // The world's water left the nozzle in the cycle before it took effect.
  bool water_flowing = false;
  // A filter jam that struck while the filter travelled: how long its move
  // had been under way (no sensor shows it until the travel is overdue).
  std::optional<double> mid_travel_s;
};

struct TransitionReport {
  double t_s = 0.0;
  std::string from;
  std::string to;
  std::string reason;
  std::string detail;
};

struct IncidentReport {
  std::string outcome;
  std::vector<FireReport> fires;
  double water_released_s = 0.0;
  double false_spray_s = 0.0;
  // Seconds of water released while its splash covered no burning fire and
  // a fire still burned: before the first landing on it, and whenever the
  // water wandered off later (water after the last fire went out is not
  // counted).
  double off_target_water_s = 0.0;
  std::vector<FaultReport> faults;
  std::vector<TransitionReport> transitions;
  std::uint64_t frames = 0;
  // The controller's landing points frame by frame against the world's.
  LandingMeasurementReport landing_measurement;
  // The landing points the controller found (each new one while it
  // sprayed) against where the world's water was landing as it was found,
  // m: how well it sees the water (by night, with the illuminator).
  std::size_t landings_found = 0;
  std::optional<double> found_landing_error_m_median;
  std::optional<double> found_landing_error_m_p90;
  // The modes the landing was found in while the controller sprayed
  // (control::name(ViewMode)), each once, in the order first used.
  std::vector<std::string> view_modes;
  // Transitions the supervisor refused (its table lacks them): 0 unless the
  // code is wrong.
  std::uint64_t illegal_transitions = 0;
  double cycle_ms_p50 = 0.0;
  double cycle_ms_p99 = 0.0;
  double wall_s = 0.0;
  std::vector<std::filesystem::path> recorded;  // the pictures --record wrote
};

struct IncidentOptions {
  bool realtime = false;
  // Called with each line of progress for a person (state changes, the
  // live landing error).
  std::function<void(const std::string&)> progress;
  std::optional<std::filesystem::path> record_dir;
  // The site's aim map, carried from incident to incident: the controller
  // starts with it and it holds what the controller learned at the end.
  // Null: the controller starts with an empty map, which is then lost.
  control::AimMap* aim_map = nullptr;
  // The pairs the jet was learned from (control::JetLearning), carried the
  // same way: the aim map is relative to the jet they fit, so carry both.
  std::vector<geometry::JetShot>* jet_shots = nullptr;
  // A test seam: the spray pattern offset the harness reads from the
  // controller's status each cycle (empty: status.spray_offset_m as it is),
  // so that a test can stand in a controller that reports its own error
  // as an offset.
  std::function<Eigen::Vector2d(const control::ControllerStatus&)> reported_spray_offset;
};

IncidentReport run_incident(const app::FiretrackConfig& config, const sim::Scenario& scenario,
                            const IncidentOptions& options = {});

// The report as firetrack-sim --json prints it. Times are from the alarm.
nlohmann::json to_json(const IncidentReport& report);

}  // namespace firetrack::harness
