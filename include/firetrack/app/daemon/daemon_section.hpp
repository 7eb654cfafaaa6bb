#pragma once
// The [daemon] table: its keys, described once, and their reader.

#include <filesystem>

#include "firetrack/app/daemon/daemon_config.hpp"
#include "firetrack/config/config_keys.hpp"
#include "firetrack/config/toml_reader.hpp"

namespace firetrack::app {

const config::Tables<DaemonConfig>& daemon_tables();

// Reads [daemon]; relative paths are taken from `config_folder`. Every
// problem is recorded in the table's document, unknown keys included.
DaemonConfig read_daemon_section(config::TableReader& table,
                                 const std::filesystem::path& config_folder);

}  // namespace firetrack::app
