#pragma once
// A configuration fragment pasted over a configuration, as an integrator
// does with what firetrack-calibrate prints: every key the fragment names
// replaces the key of the same table, every other key stays. For tests
// that read a fragment back through the configuration loader.

#include <toml++/toml.h>

#include <sstream>
#include <string>
#include <string_view>

namespace firetrack::testing_support {

inline void paste_table(toml::table& into, const toml::table& fragment) {
  for (const auto& [key, value] : fragment) {
    toml::table* existing = into[key].as_table();
    if (existing && value.is_table()) {
      paste_table(*existing, *value.as_table());
    } else {
      into.insert_or_assign(key, value);
    }
  }
}

// The configuration's text with the fragment pasted over it; throws
// toml::parse_error where either does not parse.
inline std::string paste_fragment(std::string_view config_text, std::string_view fragment_text) {
  toml::table config = toml::parse(config_text);
  paste_table(config, toml::parse(fragment_text));
  std::ostringstream text;
  text << config;
  return text.str();
}

}  // namespace firetrack::testing_support
