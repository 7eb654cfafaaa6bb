#pragma once
// The [liveview] table: its keys, described once, the rules they must hold,
// and their reader.

#include <vector>

#include "firetrack/app/liveview/liveview_config.hpp"
#include "firetrack/config/config_keys.hpp"
#include "firetrack/config/toml_reader.hpp"

namespace firetrack::app::liveview {

const config::Tables<LiveViewConfig>& liveview_tables();

// The address, and the token (its form; required off loopback).
std::vector<config::KeyProblem> validate(const LiveViewConfig& live);

// Reads [liveview] into a config with LiveViewConfig's defaults. Problems
// are recorded in the table's document, as for every section.
LiveViewConfig read_liveview_section(config::TableReader& table);

}  // namespace firetrack::app::liveview
