#pragma once
// An IPv4 address or network ("10.0.0.7", "192.168.10.0/24"): who may send
// commands to the BMS server.

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace firetrack::app::bms {

struct Ipv4Network {
  std::uint32_t address = 0;  // host byte order, host bits cleared
  int prefix_bits = 32;

  // `host` in host byte order.
  bool contains(std::uint32_t host) const;
};

// "a.b.c.d" (a /32) or "a.b.c.d/n" with n from 0 to 32; nullopt otherwise.
std::optional<Ipv4Network> parse_ipv4_network(std::string_view text);

bool any_contains(const std::vector<Ipv4Network>& networks, std::uint32_t host);

}  // namespace firetrack::app::bms
