// The shots file: one [[shot]] table per test shot, read with the project's
// schema-checked TOML reader so that every problem carries its line.

#include <cmath>

#include "firetrack/app/calibration/shots_fit.hpp"
#include "firetrack/config/config_error.hpp"
#include "firetrack/config/toml_reader.hpp"

namespace firetrack::app::calibration {

namespace {

using config::NumberRange;
using config::TableReader;

// Generous: the check against the joints' limits comes with the fit, where
// the configuration is known.
const NumberRange kAngleRange = NumberRange::between(-360.0, 360.0);
const NumberRange kGroundRange = NumberRange::between(-10000.0, 10000.0);

TestShot read_shot(TableReader& table) {
  TestShot shot;
  shot.line = table.line();
  shot.theta1_deg = table.required_number("theta1_deg", kAngleRange);
  shot.theta2_deg = table.required_number("theta2_deg", kAngleRange);
  const bool has_x = table.has("x_m");
  const bool has_y = table.has("y_m");
  const bool has_range = table.has("range_m");
  if (has_x || has_y) {
    const double x_m = table.required_number("x_m", kGroundRange);
    const double y_m = table.required_number("y_m", kGroundRange);
    shot.landing_m = Eigen::Vector2d(x_m, y_m);
    shot.range_m = std::hypot(x_m, y_m);
    if (has_range) {
      table.optional_number("range_m", NumberRange::between(0.0, 10000.0));
      table.report("range_m", "give either x_m and y_m or range_m, not both");
    }
  } else if (has_range) {
    shot.range_m = table.required_number("range_m", NumberRange::between(0.0, 10000.0));
  } else {
    table.report("", "needs the landing point (x_m and y_m) or its range (range_m)");
  }
  table.reject_unknown_keys();
  return shot;
}

Expected<std::vector<TestShot>, std::string> read_document(config::TomlDocument document,
                                                           const std::string& source_name) {
  std::vector<TestShot> shots;
  if (document.parsed()) {
    TableReader root = document.root();
    for (TableReader& table : root.table_array("shot")) shots.push_back(read_shot(table));
    root.reject_unknown_keys();
  }
  try {
    document.throw_if_issues();
  } catch (const config::ConfigError& error) {
    return unexpected(std::string(error.what()));
  }
  if (shots.empty()) return unexpected(source_name + ": has no [[shot]] table");
  return shots;
}

}  // namespace

Expected<std::vector<TestShot>, std::string> parse_shots(std::string_view toml_text,
                                                         const std::string& source_name) {
  return read_document(config::TomlDocument::parse(toml_text, source_name), source_name);
}

Expected<std::vector<TestShot>, std::string> load_shots(const std::filesystem::path& path) {
  return read_document(config::TomlDocument::load(path), path.string());
}

}  // namespace firetrack::app::calibration
