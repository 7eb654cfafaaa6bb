#include "firetrack/app/bms/ipv4_network.hpp"

#include <arpa/inet.h>

#include <charconv>
#include <string>

namespace firetrack::app::bms {
namespace {

std::uint32_t mask_of(int prefix_bits) {
  return prefix_bits == 0 ? 0U : ~std::uint32_t{0} << (32 - prefix_bits);
}

}  // namespace

bool Ipv4Network::contains(std::uint32_t host) const {
  return (host & mask_of(prefix_bits)) == address;
}

std::optional<Ipv4Network> parse_ipv4_network(std::string_view text) {
  const std::size_t slash = text.find('/');
  const std::string address_text(text.substr(0, slash));
  in_addr parsed{};
  // inet_pton takes only the dotted quad, unlike inet_aton ("10.1" is not an address here).
  if (inet_pton(AF_INET, address_text.c_str(), &parsed) != 1) return std::nullopt;
  Ipv4Network network;
  if (slash != std::string_view::npos) {
    const std::string_view bits = text.substr(slash + 1);
    const char* end = bits.data() + bits.size();
    const auto [stop, error] = std::from_chars(bits.data(), end, network.prefix_bits);
    if (bits.empty() || error != std::errc{} || stop != end || network.prefix_bits < 0 ||
        network.prefix_bits > 32) {
      return std::nullopt;
    }
  }
  network.address = ntohl(parsed.s_addr) & mask_of(network.prefix_bits);
  return network;
}

bool any_contains(const std::vector<Ipv4Network>& networks, std::uint32_t host) {
  for (const Ipv4Network& network : networks) {
    if (network.contains(host)) return true;
  }
  return false;
}

}  // namespace firetrack::app::bms
