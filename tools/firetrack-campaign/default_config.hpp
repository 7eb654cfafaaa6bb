#pragma once
// The default --config of firetrack-campaign: the source tree's
// config/sim.toml, as firetrack-sim's.

const char* default_campaign_config();
