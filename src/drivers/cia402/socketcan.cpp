#include "firetrack/drivers/cia402/socketcan.hpp"

#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>

#include "firetrack/common/errno_text.hpp"

namespace firetrack::drivers {

namespace {

std::string failure(const std::string& interface, const char* what) {
  return "SocketCAN on '" + interface + "': " + what + ": " + errno_text(errno);
}

}  // namespace

Expected<CanTransport, std::string> open_socketcan(const std::string& interface,
                                                   const std::vector<can_filter>& filters) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    return unexpected("SocketCAN: '" + interface + "' is not a valid interface name");
  }
  const unsigned index = ::if_nametoindex(interface.c_str());
  if (index == 0) {
    return unexpected("SocketCAN: there is no network interface '" + interface +
                      "' (ip link show; for a test bus: ip link add dev " + interface +
                      " type vcan)");
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0)
    return unexpected(failure(interface, "cannot open a raw CAN socket (module can-raw?)"));
  // Owned from here on, so that every failure below closes it.
  CanTransport transport(fd);

  if (!filters.empty() &&
      ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                   static_cast<socklen_t>(filters.size() * sizeof(can_filter))) < 0) {
    return unexpected(failure(interface, "cannot set the receive filters"));
  }
  const can_err_mask_t errors = CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors) < 0) {
    return unexpected(failure(interface, "cannot enable error frames"));
  }
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) < 0) {
    return unexpected(failure(interface, "cannot bind the raw CAN socket"));
  }
  if (!transport.error().empty())
    return unexpected("SocketCAN on '" + interface + "': " + transport.error());
  return transport;
}

}  // namespace firetrack::drivers
