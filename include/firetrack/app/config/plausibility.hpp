#pragma once
// Values the schema accepts but that look like a unit slip: degrees
// written in radians, lengths in feet or centimetres, a monitoring radius
// the jet cannot reach. Warnings, not errors: each can be meant, so
// --check-config prints them and still passes.

#include <vector>

#include "firetrack/app/config/config.hpp"
#include "firetrack/config/config_keys.hpp"

namespace firetrack::app {

// One warning per suspect key, each naming the key, the value and what it
// would be in the unit it looks like. The configuration must be valid.
std::vector<config::KeyProblem> plausibility_warnings(const FiretrackConfig& config);

}  // namespace firetrack::app
