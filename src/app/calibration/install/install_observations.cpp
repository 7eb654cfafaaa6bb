#include <string>

#include "firetrack/app/calibration/install.hpp"
#include "firetrack/config/config_error.hpp"
#include "firetrack/config/toml_reader.hpp"

namespace firetrack::app {
namespace {

using config::NumberRange;
using config::TableReader;
using config::TomlDocument;

std::vector<geometry::InstallObservation> read_observations(TomlDocument& document) {
  return config::read_document(document, [](TableReader& root) {
    std::vector<geometry::InstallObservation> observations;
    // Wide enough for any site; what they exclude is a typing slip.
    const NumberRange ground = NumberRange::between(-10000.0, 10000.0);
    const NumberRange pixel = NumberRange::between(-100000.0, 100000.0);
    const NumberRange angle = NumberRange::between(-720.0, 720.0);
    for (TableReader& table : root.table_array("observation")) {
      geometry::InstallObservation o;
      o.marker = table.required_string("marker");
      o.ground_m = {table.required_number("x_m", ground), table.required_number("y_m", ground)};
      o.pixel_px = {table.required_number("u_px", pixel), table.required_number("v_px", pixel)};
      o.joints = {table.required_number("theta1_deg", angle),
                  table.required_number("theta2_deg", angle)};
      table.reject_unknown_keys();
      observations.push_back(o);
    }
    if (observations.empty()) root.report("observation", "no [[observation]] entries");
    return observations;
  });
}

}  // namespace

std::vector<geometry::InstallObservation> load_install_observations(
    const std::filesystem::path& path) {
  TomlDocument document = TomlDocument::load(path);
  return read_observations(document);
}

std::vector<geometry::InstallObservation> parse_install_observations(std::string_view toml_text,
                                                                     std::string source_name) {
  TomlDocument document = TomlDocument::parse(toml_text, std::move(source_name));
  return read_observations(document);
}

}  // namespace firetrack::app
