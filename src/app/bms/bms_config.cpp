#include "firetrack/app/bms/bms_config.hpp"

#include <arpa/inet.h>

#include <algorithm>

#include "firetrack/app/bms/ipv4_network.hpp"

namespace firetrack::app::bms {
namespace {

using config::NumberRange;
using config::TableReader;

std::string trimmed(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const std::size_t last = text.find_last_not_of(" \t");
  return std::string(text.substr(first, last - first + 1));
}

// IPv4 addresses or networks, each checked.
std::vector<std::string> read_allowed_clients(TableReader& table) {
  std::vector<std::string> clients;
  for (const std::string& written : table.strings_or("allowed_clients", {})) {
    const std::string entry = trimmed(written);
    if (!parse_ipv4_network(entry)) {
      table.report(
          "allowed_clients",
          "\"" + entry + "\" is not an IPv4 address or network (\"10.0.0.7\" or \"10.0.0.0/24\")");
      continue;
    }
    clients.push_back(entry);
  }
  return clients;
}

}  // namespace

BmsServerConfig read_bms_config(TableReader& table) {
  BmsServerConfig bms;
  bms.enabled = table.boolean_or("enabled", bms.enabled);
  bms.address = table.string_or("address", bms.address);
  in_addr parsed{};
  if (inet_pton(AF_INET, bms.address.c_str(), &parsed) != 1) {
    table.report("address", "must be an IPv4 address such as \"127.0.0.1\" or \"0.0.0.0\" (got \"" +
                                bms.address + "\")");
  }
  bms.port = static_cast<int>(table.integer_or("port", bms.port, 1, 65535));
  bms.max_clients = static_cast<int>(table.integer_or("max_clients", bms.max_clients, 1, 64));
  bms.idle_timeout_s =
      table.number_or("idle_timeout_s", bms.idle_timeout_s, NumberRange::positive(86400.0));
  bms.frame_timeout_s =
      table.number_or("frame_timeout_s", bms.frame_timeout_s, NumberRange::positive(60.0));
  bms.commands_enabled = table.boolean_or("commands_enabled", bms.commands_enabled);
  bms.allowed_clients = read_allowed_clients(table);
  table.reject_unknown_keys();
  return bms;
}

}  // namespace firetrack::app::bms
