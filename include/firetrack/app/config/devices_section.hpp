#pragma once
// The [devices] section: a backend per device class and [devices.sim],
// their keys described once, the rules across the drivers' tables, and the
// reader, which hands each driver's table to the driver's own reader.

#include <filesystem>
#include <vector>

#include "firetrack/app/config/devices_config.hpp"
#include "firetrack/config/config_keys.hpp"
#include "firetrack/config/toml_reader.hpp"

namespace firetrack::app {

// [devices]' own keys and [devices.sim]'s (the drivers' tables are theirs).
const config::Tables<DevicesConfig>& devices_tables();

// The rules across the device classes and the drivers' tables (a backend
// needs its table, both axes on their own node), each at its key below
// [devices].
std::vector<config::KeyProblem> validate(const DevicesConfig& devices);

// Reads the [devices] table; `config_folder` anchors relative paths.
// Every problem is recorded in the table's document.
DevicesConfig read_devices_section(config::TableReader& table,
                                   const std::filesystem::path& config_folder);

}  // namespace firetrack::app
