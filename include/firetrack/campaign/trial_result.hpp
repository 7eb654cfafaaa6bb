#pragma once
// How one trial ended, judged only by the world's truth: the harness's
// report (firetrack-sim --json's), never the controller's belief; or how
// its worker process failed.

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace firetrack::campaign {

// The causes, in the order the table lists them: the first is success.
inline constexpr const char* kExtinguished = "extinguished";
inline constexpr const char* kNotExtinguished = "not extinguished";    // water on it, still burning
inline constexpr const char* kNoWaterOnTarget = "no water on target";  // found, never wetted
// The controller placed the fire beyond its monitoring radius (it is
// inside: drawn there), so never sprayed it.
inline constexpr const char* kLocalisedOutside = "localised outside the radius";
inline constexpr const char* kNotFound = "not found";       // never confirmed
inline constexpr const char* kOutOfReach = "out of reach";  // the controller said so
inline constexpr const char* kFault = "fault";              // the controller ended in fault
inline constexpr const char* kCrashed = "crashed";          // the worker died or failed
inline constexpr const char* kHung = "hung";                // no result within the wall bound

const std::vector<std::string>& all_causes();

struct TrialResult {
  std::size_t index = 0;
  std::uint64_t seed = 0;
  std::string cause;
  std::string detail;   // for a worker that failed: how
  nlohmann::json draw;  // to_json(TrialDraw), null where the worker wrote none
  bool has_report = false;
  std::string outcome;  // the report's
  // The first fire's figures, from the alarm, as the report gives them.
  std::optional<double> detected_s;
  std::optional<double> water_on_target_s;
  std::optional<double> extinguished_s;
  std::optional<double> first_landing_error_m;
  std::optional<double> final_landing_error_m;
  std::optional<double> localisation_error_m;
  double off_target_water_s = 0.0;
  double water_released_s = 0.0;
  double wall_s = 0.0;  // the worker's
};

// A trial whose worker wrote its report: the cause from the report.
TrialResult result_from_report(std::size_t index, std::uint64_t seed, nlohmann::json draw,
                               const nlohmann::json& report);

// A trial whose worker did not: crashed or hung, with how.
TrialResult failed_trial(std::size_t index, std::uint64_t seed, nlohmann::json draw,
                         std::string cause, std::string detail);

// {"index", "seed", "cause", "detail", "draw", "result": {figures}}.
nlohmann::json to_json(const TrialResult& result);

}  // namespace firetrack::campaign
