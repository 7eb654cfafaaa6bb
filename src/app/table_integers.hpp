#pragma once
// An int-valued key of a configuration table, for the sections that keep
// their counts as int.

#include <string_view>

#include "firetrack/config/toml_reader.hpp"

namespace firetrack::app {

inline int read_int(config::TableReader& table, std::string_view key, int current, int min,
                    int max) {
  return static_cast<int>(table.integer_or(key, current, min, max));
}

}  // namespace firetrack::app
