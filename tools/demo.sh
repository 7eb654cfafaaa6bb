#!/usr/bin/env bash
# Quick start, first command: set-up, then the main job on simulated hardware.
#
# Until the simulator lands, the main job is the paper's test layout (robot at
# H = 25 m, 0.5 m fire pans at (15,15), (25,25), (35,35), (45,45) m): for each
# fire, the pixel where the camera sees it from a scan stop, the ground
# position localised back from that pixel, and the joint command
# (theta1, theta2 of eq 8, the compensation of eq 9, theta2 + compensation).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$("$here/tools/build.sh" release)"
config="$here/config/sim.toml"
echo "The paper's layout, H = 25 m, config $config"
echo "Scan stop: camera at theta2 = 55 deg, theta1 = 3 deg past each fire's azimuth."
echo
"$build_dir/bin/firetrack-calibrate" layout --config "$config" --table \
  --fire 15,15 --fire 25,25 --fire 35,35 --fire 45,45
