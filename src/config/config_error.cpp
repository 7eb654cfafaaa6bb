#include "firetrack/config/config_error.hpp"

#include <sstream>

namespace firetrack::config {

namespace {

std::string join(const std::vector<ConfigIssue>& issues) {
  std::string text;
  for (const ConfigIssue& issue : issues) {
    if (!text.empty()) text += '\n';
    text += issue.to_string();
  }
  return text;
}

}  // namespace

std::string ConfigIssue::to_string() const {
  // A stream rather than string concatenation: GCC 12 raises a false
  // -Wrestrict on chained std::string appends at -O3.
  std::ostringstream text;
  text << file;
  if (line > 0) text << ':' << line;
  text << ": ";
  if (!key.empty()) text << key << ": ";
  text << message;
  return text.str();
}

ConfigError::ConfigError(std::vector<ConfigIssue> issues)
    : std::runtime_error(join(issues)), issues_(std::move(issues)) {}

}  // namespace firetrack::config
