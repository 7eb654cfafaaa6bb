// The scenario loader on arbitrary text: a scenario, or config::ConfigError
// naming what is wrong; any other exception, a crash or undefined
// behaviour is a bug.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "firetrack/config/config_error.hpp"
#include "firetrack/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const firetrack::sim::Scenario scenario = firetrack::sim::parse_scenario(text, "fuzz.toml");
  } catch (const firetrack::config::ConfigError&) {
    // The clear error a bad file gives.
  }
  return 0;
}
