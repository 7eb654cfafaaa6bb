#include "firetrack/campaign/trial_result.hpp"

#include <utility>

namespace firetrack::campaign {
namespace {

std::optional<double> number_at(const nlohmann::json& object, const char* key) {
  const auto found = object.find(key);
  if (found == object.end() || !found->is_number()) return std::nullopt;
  return found->get<double>();
}

nlohmann::json optional_number(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

// The cause of a trial from its report: the controller's fault first,
// then its own word that the fire was out of reach (fires[].out_of_reach,
// where the report has it), then how far it got with the fire.
std::string cause_of(const nlohmann::json& report, const nlohmann::json& fire) {
  const std::string outcome = report.value("outcome", "");
  if (outcome == "fault") return kFault;
  if (fire.is_object() && fire.value("out_of_reach", false)) return kOutOfReach;
  if (outcome == "extinguished") return kExtinguished;
  if (!fire.is_object() || !number_at(fire, "detected_s")) return kNotFound;
  if (!number_at(fire, "water_on_target_s")) {
    for (const nlohmann::json& transition : report.value("transitions", nlohmann::json::array())) {
      if (transition.value("reason", "") == "fire_outside_radius") return kLocalisedOutside;
    }
    return kNoWaterOnTarget;
  }
  return kNotExtinguished;
}

}  // namespace

const std::vector<std::string>& all_causes() {
  static const std::vector<std::string> causes{
      kExtinguished, kNotExtinguished, kNoWaterOnTarget, kLocalisedOutside,
      kNotFound,     kOutOfReach,      kFault,           kCrashed,
      kHung};
  return causes;
}

TrialResult result_from_report(std::size_t index, std::uint64_t seed, nlohmann::json draw,
                               const nlohmann::json& report) {
  TrialResult result;
  result.index = index;
  result.seed = seed;
  result.draw = std::move(draw);
  result.has_report = true;
  result.outcome = report.value("outcome", "");
  const nlohmann::json fires = report.value("fires", nlohmann::json::array());
  const nlohmann::json fire = fires.empty() ? nlohmann::json() : fires.front();
  result.cause = cause_of(report, fire);
  if (fire.is_object()) {
    result.detected_s = number_at(fire, "detected_s");
    result.water_on_target_s = number_at(fire, "water_on_target_s");
    result.extinguished_s = number_at(fire, "extinguished_s");
    result.first_landing_error_m = number_at(fire, "first_landing_error_m");
    result.final_landing_error_m = number_at(fire, "final_landing_error_m");
    result.localisation_error_m = number_at(fire, "localisation_error_m");
  }
  result.off_target_water_s = number_at(report, "off_target_water_s").value_or(0.0);
  result.water_released_s = number_at(report, "water_released_s").value_or(0.0);
  result.wall_s = number_at(report, "wall_s").value_or(0.0);
  return result;
}

TrialResult failed_trial(std::size_t index, std::uint64_t seed, nlohmann::json draw,
                         std::string cause, std::string detail) {
  TrialResult result;
  result.index = index;
  result.seed = seed;
  result.draw = std::move(draw);
  result.cause = std::move(cause);
  result.detail = std::move(detail);
  return result;
}

nlohmann::json to_json(const TrialResult& result) {
  nlohmann::json figures{
      {"outcome", result.has_report ? nlohmann::json(result.outcome) : nlohmann::json(nullptr)},
      {"detected_s", optional_number(result.detected_s)},
      {"water_on_target_s", optional_number(result.water_on_target_s)},
      {"extinguished_s", optional_number(result.extinguished_s)},
      {"first_landing_error_m", optional_number(result.first_landing_error_m)},
      {"final_landing_error_m", optional_number(result.final_landing_error_m)},
      {"localisation_error_m", optional_number(result.localisation_error_m)},
      {"off_target_water_s", result.off_target_water_s},
      {"water_released_s", result.water_released_s},
      {"wall_s", result.wall_s}};
  nlohmann::json out{{"index", result.index},
                     {"seed", result.seed},
                     {"cause", result.cause},
                     {"draw", result.draw},
                     {"result", std::move(figures)}};
  if (!result.detail.empty()) out["detail"] = result.detail;
  return out;
}

}  // namespace firetrack::campaign
