#pragma once
// What is wrong with a configuration or scenario file, each problem naming
// the file, the line and the key, so that one message tells an integrator
// exactly what to fix.

#include <stdexcept>
#include <string>
#include <vector>

namespace firetrack::config {

struct ConfigIssue {
  std::string file;
  int line = 0;     // 1-based; 0 where no line applies (an unreadable file)
  std::string key;  // dotted path, e.g. "robot.height_m"; empty for syntax errors
  std::string message;

  // "file:line: key: message"
  std::string to_string() const;
};

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<ConfigIssue> issues);
  const std::vector<ConfigIssue>& issues() const { return issues_; }

 private:
  std::vector<ConfigIssue> issues_;
};

}  // namespace firetrack::config
