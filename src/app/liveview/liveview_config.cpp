#include "firetrack/app/liveview/liveview_config.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cstring>

namespace firetrack::app::liveview {
namespace {

using config::NumberRange;
using config::TableReader;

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

LiveViewConfig read_liveview_config(TableReader& table) {
  LiveViewConfig live;
  live.enabled = table.boolean_or("enabled", live.enabled);
  live.address = table.string_or("address", live.address);
  const bool address_valid = is_ip_address(live.address);
  if (!address_valid) {
    table.report("address",
                 "must be an IPv4 or IPv6 address such as \"127.0.0.1\", \"0.0.0.0\" or \"::1\" "
                 "(got \"" +
                     live.address + "\")");
  }
  live.port = static_cast<int>(table.integer_or("port", live.port, 1, 65535));
  live.token = table.string_or("token", live.token);
  if (!live.token.empty() && (live.token.size() < kMinTokenLength || !url_safe(live.token))) {
    table.report("token", "must be at least " + std::to_string(kMinTokenLength) +
                              " characters of A-Z, a-z, 0-9, '-', '.', '_' or '~' (for example "
                              "the output of `openssl rand -hex 16`)");
  }
  if (address_valid && live.token.empty() && !is_loopback_address(live.address)) {
    // An absent key is reported at the table's own line.
    table.report("token", "is required where the address (\"" + live.address +
                              "\") is not a loopback address: anyone on the network could watch");
  }
  live.max_clients = static_cast<int>(table.integer_or("max_clients", live.max_clients, 1, 16));
  live.stream_fps = table.number_or("stream_fps", live.stream_fps, NumberRange::positive(30.0));
  live.jpeg_quality = static_cast<int>(table.integer_or("jpeg_quality", live.jpeg_quality, 1, 100));
  table.reject_unknown_keys();
  return live;
}

}  // namespace firetrack::app::liveview
