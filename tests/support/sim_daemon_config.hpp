#pragma once
// firetrackd on the simulated world, for tests that run it as a process:
// config/sim.toml rewritten so that tests can run side by side.

#include <filesystem>
#include <sstream>
#include <string>

namespace firetrack::testing_support {

// A stream, not chained string appends: GCC 12 raises a false -Wrestrict on
// those at -O3 (see config_error.cpp).
template <typename... Parts>
std::string text_of(const Parts&... parts) {
  std::ostringstream text;
  (text << ... << parts);
  return text.str();
}

// A TCP port nobody listens on now.
int free_port();

// config/sim.toml written to the temporary folder as `name`, with its
// scenario made absolute, the world at `speed`, its aim map in the
// temporary folder (`name`.aim_map.json), its BMS server on `bms_port` and
// no live view.
std::filesystem::path sim_config(const std::string& name, const std::string& scenario, double speed,
                                 int bms_port = free_port());

// A folder in the temporary folder, emptied.
std::filesystem::path fresh_folder(const std::string& name);

}  // namespace firetrack::testing_support
