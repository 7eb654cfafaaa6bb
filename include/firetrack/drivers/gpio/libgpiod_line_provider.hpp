#pragma once
// The line provider on libgpiod 1.6 (the character device /dev/gpiochipN,
// through its C++ binding): every line requested with the consumer label
// "firetrack", active-high, so that gpioinfo shows who holds it.

#include <string>

#include "firetrack/drivers/gpio/line_provider.hpp"

namespace firetrack::drivers {

class LibgpiodLineProvider final : public LineProvider {
 public:
  explicit LibgpiodLineProvider(std::string consumer = "firetrack");

  LineResult<std::unique_ptr<InputLine>> open_input(const LineAddress& address,
                                                    LineBias bias) override;
  LineResult<std::unique_ptr<EventLine>> open_edge_input(const LineAddress& address,
                                                         LineBias bias) override;
  LineResult<std::unique_ptr<OutputLine>> open_output(const LineAddress& address,
                                                      bool initial_high) override;

 private:
  std::string consumer_;
};

}  // namespace firetrack::drivers
