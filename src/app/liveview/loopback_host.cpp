#include "loopback_host.hpp"

#include <string>

#include "firetrack/app/liveview/liveview_config.hpp"

namespace firetrack::app::liveview {

bool is_loopback_host(std::string_view host_header) {
  std::string_view host = host_header;
  if (!host.empty() && host.front() == '[') {
    const std::size_t close = host.find(']');
    if (close == std::string_view::npos) return false;
    host = host.substr(1, close - 1);
  } else if (const std::size_t colon = host.find(':'); colon != std::string_view::npos) {
    host = host.substr(0, colon);
  }
  if (host == "localhost" || host == "localhost.") return true;
  return is_loopback_address(std::string(host));
}

}  // namespace firetrack::app::liveview
