// The configuration loader on arbitrary text. parse_config either returns a
// configuration or throws config::ConfigError: any other exception, a
// crash or undefined behaviour is a bug. A configuration it accepts must
// also build its geometry, as firetrackd does next ("validated completely
// before anything uses it", config.hpp).

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "firetrack/app/config/config.hpp"
#include "firetrack/app/wiring/geometry_model.hpp"
#include "firetrack/config/config_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const firetrack::app::FiretrackConfig config = firetrack::app::parse_config(text, "fuzz.toml");
    const firetrack::app::GeometryModel model(config);
  } catch (const firetrack::config::ConfigError&) {
    // The clear error a bad file gives.
  }
  return 0;
}
