// The SDO abort codes of CiA 301 (section 7.2.4.3.17), as text.

#include <array>
#include <utility>

#include "firetrack/drivers/cia402/sdo_client.hpp"

namespace firetrack::drivers::canopen {

namespace {

using Entry = std::pair<std::uint32_t, std::string_view>;

constexpr std::array kAbortCodes{
    Entry{0x05030000, "toggle bit not alternated"},
    Entry{0x05040000, "SDO protocol timed out"},
    Entry{0x05040001, "client/server command specifier not valid or unknown"},
    Entry{0x05040002, "invalid block size"},
    Entry{0x05040003, "invalid sequence number"},
    Entry{0x05040004, "CRC error"},
    Entry{0x05040005, "out of memory"},
    Entry{0x06010000, "unsupported access to an object"},
    Entry{0x06010001, "attempt to read a write-only object"},
    Entry{0x06010002, "attempt to write a read-only object"},
    Entry{0x06020000, "object does not exist in the object dictionary"},
    Entry{0x06040041, "object cannot be mapped to the PDO"},
    Entry{0x06040042, "the mapped objects would exceed the PDO length"},
    Entry{0x06040043, "general parameter incompatibility"},
    Entry{0x06040047, "general internal incompatibility in the device"},
    Entry{0x06060000, "access failed because of a hardware error"},
    Entry{0x06070010, "data type does not match: length of service parameter does not match"},
    Entry{0x06070012, "data type does not match: length of service parameter too high"},
    Entry{0x06070013, "data type does not match: length of service parameter too low"},
    Entry{0x06090011, "sub-index does not exist"},
    Entry{0x06090030, "invalid value for parameter"},
    Entry{0x06090031, "value of parameter written too high"},
    Entry{0x06090032, "value of parameter written too low"},
    Entry{0x06090036, "maximum value is less than minimum value"},
    Entry{0x060A0023, "resource not available: SDO connection"},
    Entry{0x08000000, "general error"},
    Entry{0x08000020, "data cannot be transferred or stored to the application"},
    Entry{0x08000021, "data cannot be transferred or stored because of local control"},
    Entry{0x08000022, "data cannot be transferred or stored in the present device state"},
    Entry{0x08000023, "no object dictionary present"},
    Entry{0x08000024, "no data available"},
};

}  // namespace

std::string_view sdo_abort_text(std::uint32_t abort_code) {
  for (const auto& [code, text] : kAbortCodes) {
    if (code == abort_code) return text;
  }
  return "unknown abort code";
}

}  // namespace firetrack::drivers::canopen
