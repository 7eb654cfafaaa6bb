#pragma once
// What --check-config adds to the schema's checks: what the daemon will
// need from this machine when it starts. The files the configuration
// names exist and load (the simulated world's scenario), the folders it
// writes to can be written or made, and its servers do not share a port.
// Checked as the user running the check: under systemd the daemon runs as
// the firetrack user, so run it as that user to be sure.

#include <vector>

#include "firetrack/app/config/config.hpp"
#include "firetrack/config/config_keys.hpp"

namespace firetrack::app {

// Every problem found, each naming its key and the resolved path or port.
std::vector<config::KeyProblem> deployment_problems(const FiretrackConfig& config);

}  // namespace firetrack::app
