#include "firetrack/app/liveview/liveview_section.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cstring>

#include "firetrack/config/read_keys.hpp"

namespace firetrack::app::liveview {
namespace {

using config::NumberRange;

bool is_ip_address(const std::string& address) {
  in_addr v4{};
  in6_addr v6{};
  return inet_pton(AF_INET, address.c_str(), &v4) == 1 ||
         inet_pton(AF_INET6, address.c_str(), &v6) == 1;
}

// Characters that go into a query string as they are, so that the token
// needs no escaping in a URL (RFC 3986 unreserved).
bool url_safe(const std::string& token) {
  return std::all_of(token.begin(), token.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '.' || c == '_' || c == '~';
  });
}

}  // namespace

bool is_loopback_address(const std::string& address) {
  in_addr v4{};
  if (inet_pton(AF_INET, address.c_str(), &v4) == 1) {
    return (ntohl(v4.s_addr) >> 24) == 127;
  }
  in6_addr v6{};
  if (inet_pton(AF_INET6, address.c_str(), &v6) != 1) return false;
  if (IN6_IS_ADDR_LOOPBACK(&v6)) return true;
  return IN6_IS_ADDR_V4MAPPED(&v6) && v6.s6_addr[12] == 127;
}

const config::Tables<LiveViewConfig>& liveview_tables() {
  using Live = LiveViewConfig;
  static const config::Tables<Live> tables{{
      "",
      "docs/liveview.md",
      {
          config::boolean("enabled", &Live::enabled, "serve the live view"),
          config::text("address", &Live::address,
                       "the IPv4 or IPv6 address to listen on; a token is needed off loopback"),
          config::integer("port", &Live::port, 1, 65535, "", "TCP port"),
          config::text("token", &Live::token,
                       "every request must carry it where set; at least 16 characters of "
                       "A-Z a-z 0-9 - . _ ~"),
          config::integer("max_clients", &Live::max_clients, 1, 16, "",
                          "MJPEG streams at once; one more is answered 503"),
          config::number("stream_fps", &Live::stream_fps, NumberRange::positive(30.0), "frames/s",
                         "frames a second at most, copied off the control thread"),
          config::integer("jpeg_quality", &Live::jpeg_quality, 1, 100, "",
                          "JPEG quality of the stream"),
      },
  }};
  return tables;
}

std::vector<config::KeyProblem> validate(const LiveViewConfig& live) {
  std::vector<config::KeyProblem> problems = config::check_tables(liveview_tables(), live);
  const bool address_valid = is_ip_address(live.address);
  if (!address_valid) {
    problems.push_back({"address",
                        "must be an IPv4 or IPv6 address such as \"127.0.0.1\", \"0.0.0.0\" or "
                        "\"::1\" (got \"" +
                            live.address + "\")"});
  }
  if (!live.token.empty() && (live.token.size() < kMinTokenLength || !url_safe(live.token))) {
    problems.push_back({"token", "must be at least " + std::to_string(kMinTokenLength) +
                                     " characters of A-Z, a-z, 0-9, '-', '.', '_' or '~' (for "
                                     "example the output of `openssl rand -hex 16`)"});
  }
  if (address_valid && live.token.empty() && !is_loopback_address(live.address)) {
    // An absent key is reported at the table's own line.
    problems.push_back({"token", "is required where the address (\"" + live.address +
                                     "\") is not a loopback address: anyone on the network "
                                     "could watch"});
  }
  return problems;
}

LiveViewConfig read_liveview_section(config::TableReader& table) {
  LiveViewConfig live;
  config::read_section(table, liveview_tables(), live);
  config::report_problems(table, validate(live));
  return live;
}

}  // namespace firetrack::app::liveview
