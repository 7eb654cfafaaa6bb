#pragma once
// The [bms] table: its keys, described once, the rules they must hold, and
// their reader.

#include <vector>

#include "firetrack/app/bms/bms_config.hpp"
#include "firetrack/config/config_keys.hpp"
#include "firetrack/config/toml_reader.hpp"

namespace firetrack::app::bms {

const config::Tables<BmsServerConfig>& bms_tables();

// The address and every allowed client IPv4, each problem at its key.
std::vector<config::KeyProblem> validate(const BmsServerConfig& bms);

// Reads [bms] into a config with BmsServerConfig's defaults. Problems are
// recorded in the table's document, as for every section.
BmsServerConfig read_bms_section(config::TableReader& table);

}  // namespace firetrack::app::bms
