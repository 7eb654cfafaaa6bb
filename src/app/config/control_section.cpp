#include "firetrack/app/config/control_section.hpp"

#include "firetrack/config/read_keys.hpp"

namespace firetrack::app {

control::ControlConfig read_control_section(config::TableReader& table) {
  control::ControlConfig control;
  config::read_section(table, control::control_tables(), control);
  return control;
}

}  // namespace firetrack::app
