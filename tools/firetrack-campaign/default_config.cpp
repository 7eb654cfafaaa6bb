// On this small file's command line alone, so that main.cpp's object is the
// same in every clone of the sources (and ccache finds it from another
// clone).

#include "default_config.hpp"

const char* default_campaign_config() { return FIRETRACK_DEFAULT_SIM_CONFIG; }
