#include "firetrack/drivers/gpio/line_provider.hpp"

namespace firetrack::drivers {

std::string describe(const LineAddress& address) {
  if (const auto* name = std::get_if<std::string>(&address.line)) {
    return address.chip + " line '" + *name + "'";
  }
  return address.chip + " line " + std::to_string(std::get<unsigned int>(address.line));
}

}  // namespace firetrack::drivers
