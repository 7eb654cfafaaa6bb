#include "firetrack/drivers/cia402/cia402_section.hpp"

#include "firetrack/config/read_keys.hpp"

namespace firetrack::drivers {

Cia402AxisConfig read_cia402_axis_section(config::TableReader& table) {
  Cia402AxisConfig config;
  config::read_section(table, cia402_axis_tables(), config);
  // Deceleration follows the acceleration, and quick stop twice that,
  // unless given.
  if (!table.has("deceleration_dps2")) config.deceleration_dps2 = config.acceleration_dps2;
  if (!table.has("quick_stop_deceleration_dps2")) {
    config.quick_stop_deceleration_dps2 = 2.0 * config.deceleration_dps2;
  }
  config::report_problems(table, validate_keys(config));
  return config;
}

}  // namespace firetrack::drivers
