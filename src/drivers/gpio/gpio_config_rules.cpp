#include "gpio_config_rules.hpp"

#include <cmath>

namespace firetrack::drivers {

namespace {

// A line whose chip or name is missing has been reported already and
// compares equal to every other such line: leave it out of the comparison.
bool complete(const GpioLine& line) {
  if (line.address.chip.empty()) return false;
  const auto* name = std::get_if<std::string>(&line.address.line);
  return name == nullptr || !name->empty();
}

void check_shared_lines(const std::vector<RoleLine>& lines, std::vector<RuleViolation>& problems) {
  for (std::size_t index = 0; index < lines.size(); ++index) {
    if (!complete(*lines[index].line)) continue;
    for (std::size_t earlier = 0; earlier < index; ++earlier) {
      if (!complete(*lines[earlier].line)) continue;
      if (lines[index].line->address == lines[earlier].line->address) {
        problems.push_back({std::string(lines[index].role),
                            "uses the same line as " + std::string(lines[earlier].role) + " (" +
                                describe(lines[index].line->address) + ")"});
        break;
      }
    }
  }
}

void check_filter_lines(const GpioConfig& config, std::vector<RuleViolation>& problems) {
  if (config.filter_limit_in.has_value() != config.filter_limit_out.has_value()) {
    const bool has_in = config.filter_limit_in.has_value();
    problems.push_back({has_in ? "filter_limit_in" : "filter_limit_out",
                        std::string("limit switches go at both ends or at neither: ") +
                            (has_in ? "filter_limit_out" : "filter_limit_in") + " is missing"});
  }
  struct FilterLine {
    std::string_view role;
    bool present;
  };
  const FilterLine filter_lines[] = {
      {"filter_select", config.filter_select.has_value()},
      {"filter_direction", config.filter_direction.has_value()},
      {"filter_enable", config.filter_enable.has_value()},
      {"filter_limit_in", config.filter_limit_in.has_value()},
      {"filter_limit_out", config.filter_limit_out.has_value()},
  };
  if (!config.filter) {
    for (const FilterLine& line : filter_lines) {
      if (!line.present) continue;
      problems.push_back({std::string(line.role),
                          "is a filter line, but there is no [filter] table (give one with mode "
                          "and travel_s, or remove this line)"});
    }
    return;
  }
  const bool select = config.filter->drive == FilterDrive::select;
  const std::string mode = select ? "\"select\"" : "\"direction_enable\"";
  // The first line drives in select mode, the next two in direction_enable.
  for (std::size_t index = 0; index < 3; ++index) {
    const FilterLine& line = filter_lines[index];
    const bool needed = (index == 0) == select;
    if (line.present && !needed) {
      problems.push_back({std::string(line.role), "is not used with mode = " + mode});
    } else if (!line.present && needed) {
      problems.push_back({"filter", "mode = " + mode + " needs the line " + std::string(line.role) +
                                        " (a " + std::string(line.role) +
                                        " table beside this one)"});
    }
  }
}

}  // namespace

std::vector<RoleLine> role_lines(const GpioConfig& config) {
  std::vector<RoleLine> lines{
      {"fire_alarm", &config.fire_alarm},
      {"estop", &config.estop},
      {"water_flow", &config.water_flow},
      {"valve", &config.valve},
      {"pump", &config.pump},
      {"relay_fire_confirmed", &config.relay_fire_confirmed},
      {"relay_spraying", &config.relay_spraying},
      {"relay_fault", &config.relay_fault},
  };
  const auto add = [&lines](std::string_view role, const std::optional<GpioLine>& line) {
    if (line) lines.push_back({role, &*line});
  };
  add("filter_select", config.filter_select);
  add("filter_direction", config.filter_direction);
  add("filter_enable", config.filter_enable);
  add("filter_limit_in", config.filter_limit_in);
  add("filter_limit_out", config.filter_limit_out);
  return lines;
}

std::vector<RuleViolation> cross_key_problems(const GpioConfig& config) {
  std::vector<RuleViolation> problems;
  check_shared_lines(role_lines(config), problems);
  check_filter_lines(config, problems);
  return problems;
}

std::vector<std::string> validate(const GpioConfig& config) {
  std::vector<std::string> problems;
  for (const RoleLine& entry : role_lines(config)) {
    const std::string role(entry.role);
    if (entry.line->address.chip.empty()) problems.push_back(role + ": the chip is empty");
    const auto* name = std::get_if<std::string>(&entry.line->address.line);
    if (name != nullptr && name->empty()) problems.push_back(role + ": the line name is empty");
  }
  if (config.filter) {
    const FilterSettings& filter = *config.filter;
    if (!(std::isfinite(filter.travel_s) && filter.travel_s > 0.0)) {
      problems.push_back("filter: travel_s must be a positive number of seconds");
    }
    if (!(std::isfinite(filter.margin_s) && filter.margin_s >= 0.0)) {
      problems.push_back("filter: margin_s must be zero or a positive number of seconds");
    }
    if (!(std::isfinite(filter.poll_interval_s) && filter.poll_interval_s > 0.0 &&
          filter.poll_interval_s <= 1.0)) {
      problems.push_back("filter: the poll interval must be more than 0 and at most 1 s");
    }
  }
  for (const RuleViolation& problem : cross_key_problems(config)) {
    problems.push_back(problem.key + ": " + problem.message);
  }
  return problems;
}

}  // namespace firetrack::drivers
