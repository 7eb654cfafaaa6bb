// Emergency error codes by class (CiA 301 table 21, CiA 402 additions):
// the exact code where it is a common one, else its group.

#include <array>
#include <utility>

#include "firetrack/drivers/cia402/canopen.hpp"

namespace firetrack::drivers::canopen {

namespace {

using Entry = std::pair<std::uint16_t, std::string_view>;

constexpr std::array kExactCodes{
    Entry{0x0000, "error reset or no error"},
    Entry{0x1000, "generic error"},
    Entry{0x2310, "continuous over-current"},
    Entry{0x2320, "short circuit or earth leakage"},
    Entry{0x2330, "earth leakage"},
    Entry{0x2340, "short circuit"},
    Entry{0x3210, "DC link over-voltage"},
    Entry{0x3220, "DC link under-voltage"},
    Entry{0x4210, "excess device temperature"},
    Entry{0x4310, "excess drive temperature"},
    Entry{0x5530, "EEPROM or data memory"},
    Entry{0x7121, "motor blocked"},
    Entry{0x7305, "incremental encoder 1 fault"},
    Entry{0x7320, "position sensor fault"},
    Entry{0x8110, "CAN overrun, frames lost"},
    Entry{0x8120, "CAN in error-passive mode"},
    Entry{0x8130, "life guard or heartbeat error"},
    Entry{0x8140, "recovered from bus-off"},
    Entry{0x8150, "CAN-ID collision"},
    Entry{0x8210, "PDO not processed: length error"},
    Entry{0x8220, "PDO length exceeded"},
    Entry{0x8250, "RPDO timeout"},
    Entry{0x8611, "following error"},
    Entry{0x8612, "reference limit"},
};

constexpr std::array kGroups{
    Entry{0x2100, "current, device input side"},
    Entry{0x2200, "current inside the device"},
    Entry{0x2300, "current, device output side"},
    Entry{0x3100, "mains voltage"},
    Entry{0x3200, "voltage inside the device"},
    Entry{0x3300, "output voltage"},
    Entry{0x4100, "ambient temperature"},
    Entry{0x4200, "device temperature"},
    Entry{0x4300, "drive temperature"},
    Entry{0x6100, "internal software"},
    Entry{0x6200, "user software"},
    Entry{0x6300, "data set"},
    Entry{0x7100, "power module"},
    Entry{0x7200, "measurement circuit"},
    Entry{0x7300, "sensor"},
    Entry{0x7500, "communication module"},
    Entry{0x8100, "CAN communication"},
    Entry{0x8200, "protocol error"},
    Entry{0x8300, "torque control"},
    Entry{0x8400, "velocity control"},
    Entry{0x8500, "position control"},
    Entry{0x8600, "positioning control"},
    Entry{0xFF00, "device specific"},
};

constexpr std::array kClasses{
    Entry{0x1000, "generic error"},
    Entry{0x2000, "current"},
    Entry{0x3000, "voltage"},
    Entry{0x4000, "temperature"},
    Entry{0x5000, "device hardware"},
    Entry{0x6000, "device software"},
    Entry{0x7000, "additional modules"},
    Entry{0x8000, "monitoring"},
    Entry{0x9000, "external error"},
    Entry{0xF000, "additional functions"},
};

template <std::size_t N>
std::string_view find(const std::array<Entry, N>& table, std::uint16_t code) {
  for (const auto& [key, text] : table) {
    if (key == code) return text;
  }
  return {};
}

}  // namespace

std::string_view emergency_code_text(std::uint16_t error_code) {
  if (auto text = find(kExactCodes, error_code); !text.empty()) return text;
  if (auto text = find(kGroups, error_code & 0xFF00); !text.empty()) return text;
  if (auto text = find(kClasses, error_code & 0xF000); !text.empty()) return text;
  return "unknown error code";
}

}  // namespace firetrack::drivers::canopen
