#pragma once
// Opening a SocketCAN raw socket as a CanTransport: bound to one interface,
// receiving only the frames of the given filters plus the controller's
// error frames (bus-off, error-passive, restarted).

#include <linux/can.h>

#include <string>
#include <vector>

#include "firetrack/common/expected.hpp"
#include "firetrack/drivers/cia402/can_transport.hpp"

namespace firetrack::drivers {

// `filters` empty receives every frame. The error names the interface and
// what failed (no such interface, no CAN support in the kernel, ...).
Expected<CanTransport, std::string> open_socketcan(const std::string& interface,
                                                   const std::vector<can_filter>& filters);

}  // namespace firetrack::drivers
