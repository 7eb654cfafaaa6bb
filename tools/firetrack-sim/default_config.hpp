#pragma once
// The default --config of firetrack-sim: the source tree's config/sim.toml.

const char* default_sim_config();
