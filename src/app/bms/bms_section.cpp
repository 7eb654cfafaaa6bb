#include "firetrack/app/bms/bms_section.hpp"

#include <arpa/inet.h>

#include "firetrack/app/bms/ipv4_network.hpp"
#include "firetrack/config/read_keys.hpp"

namespace firetrack::app::bms {
namespace {

std::string trimmed(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const std::size_t last = text.find_last_not_of(" \t");
  return std::string(text.substr(first, last - first + 1));
}

}  // namespace

const config::Tables<BmsServerConfig>& bms_tables() {
  using config::NumberRange;
  using Bms = BmsServerConfig;
  static const config::Tables<Bms> tables{{
      "",
      "docs/modbus.md",
      {
          config::boolean("enabled", &Bms::enabled, "start the server"),
          config::text("address", &Bms::address,
                       "the IPv4 address to listen on; \"0.0.0.0\": every interface"),
          config::integer("port", &Bms::port, 1, 65535, "", "TCP port"),
          config::integer("max_clients", &Bms::max_clients, 1, 64, "", "clients at once"),
          config::number("idle_timeout_s", &Bms::idle_timeout_s, NumberRange::positive(86400.0),
                         "s", "a client sending no complete request this long is closed"),
          config::number("frame_timeout_s", &Bms::frame_timeout_s, NumberRange::positive(60.0), "s",
                         "a request begun must be complete within this"),
          config::boolean("commands_enabled", &Bms::commands_enabled,
                          "accept commands from the allowed clients; read-only unless true"),
          config::texts("allowed_clients", &Bms::allowed_clients,
                        "IPv4 addresses or networks (\"10.0.0.0/24\") allowed to send commands"),
      },
  }};
  return tables;
}

std::vector<config::KeyProblem> validate(const BmsServerConfig& bms) {
  std::vector<config::KeyProblem> problems = config::check_tables(bms_tables(), bms);
  in_addr parsed{};
  if (inet_pton(AF_INET, bms.address.c_str(), &parsed) != 1) {
    problems.push_back({"address",
                        "must be an IPv4 address such as \"127.0.0.1\" or \"0.0.0.0\" "
                        "(got \"" +
                            bms.address + "\")"});
  }
  for (const std::string& entry : bms.allowed_clients) {
    if (!parse_ipv4_network(entry)) {
      problems.push_back({"allowed_clients", "\"" + entry +
                                                 "\" is not an IPv4 address or network "
                                                 "(\"10.0.0.7\" or \"10.0.0.0/24\")"});
    }
  }
  return problems;
}

BmsServerConfig read_bms_section(config::TableReader& table) {
  BmsServerConfig bms;
  config::read_section(table, bms_tables(), bms);
  for (std::string& entry : bms.allowed_clients) entry = trimmed(entry);
  config::report_problems(table, validate(bms));
  // Only clients that parse are kept (the file has been refused anyway).
  std::erase_if(bms.allowed_clients,
                [](const std::string& entry) { return !parse_ipv4_network(entry); });
  return bms;
}

}  // namespace firetrack::app::bms
