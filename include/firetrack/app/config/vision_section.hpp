#pragma once
// The [vision] tables' keys (paths below [vision]) and the rules across
// them, each problem at its key below [vision].

#include <vector>

#include "firetrack/app/config/vision_config.hpp"
#include "firetrack/config/config_keys.hpp"

namespace firetrack::app {

const config::Tables<VisionConfig>& vision_tables();
std::vector<config::KeyProblem> validate(const VisionConfig& vision);

}  // namespace firetrack::app
