#pragma once
// The [liveview] table: firetrackd's read-only view over HTTP for
// commissioning and watching an incident (docs/liveview.md). Off by
// default; loopback unless configured, and then only with a token.

#include <cstddef>
#include <string>

namespace firetrack::app::liveview {

struct LiveViewConfig {
  bool enabled = false;
  std::string address = "127.0.0.1";  // an IPv4 or IPv6 address to listen on
  int port = 8080;                    // 0 (tests only): a free port, see LiveView::port()
  // Every request must carry it (?token=... or Authorization: Bearer ...)
  // where it is set; required where the address is not loopback.
  std::string token;
  int max_clients = 2;      // streams at once; one more gets 503
  double stream_fps = 5.0;  // frames a second at most, copied off the control thread
  int jpeg_quality = 70;    // 1 to 100
};

// Shorter tokens are refused: a token is all that guards a view of the site.
inline constexpr std::size_t kMinTokenLength = 16;

// 127.0.0.0/8 or ::1 (and ::ffff:127.x.x.x): reachable from this machine only.
bool is_loopback_address(const std::string& address);

}  // namespace firetrack::app::liveview
