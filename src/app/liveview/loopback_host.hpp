#pragma once
// Without a token the live view answers only requests addressed to this
// machine by a loopback name: a web page elsewhere that points a name of
// its own at 127.0.0.1 (DNS rebinding) cannot read it from a browser
// running here.

#include <string_view>

namespace firetrack::app::liveview {

// True for a Host header naming loopback: "localhost", 127.x.x.x or [::1],
// each with or without a port.
bool is_loopback_host(std::string_view host_header);

}  // namespace firetrack::app::liveview
