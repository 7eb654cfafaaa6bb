#pragma once
// The [records] table: its keys, described once, and their reader.

#include <filesystem>

#include "firetrack/app/records/records_config.hpp"
#include "firetrack/config/config_keys.hpp"
#include "firetrack/config/toml_reader.hpp"

namespace firetrack::app::records {

const config::Tables<RecordsConfig>& records_tables();

// Reads the [records] table (every key optional). A relative directory is
// taken from the configuration file's folder. Problems are recorded in the
// table's document; unknown keys are reported.
RecordsConfig read_records_section(config::TableReader& table,
                                   const std::filesystem::path& config_folder);

}  // namespace firetrack::app::records
