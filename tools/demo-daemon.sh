#!/usr/bin/env bash
# The demo's last step (tools/demo.sh), on its own so that a test runs it
# just as the demo does (tests/tools/demo_daemon_test.cpp):
#   tools/demo-daemon.sh BIN_DIR CONFIG OUTPUT_DIR
# firetrackd from BIN_DIR on CONFIG (the demo: config/sim.toml) through one
# incident at four times real time, its log (journald's form) on stderr.
# What it writes goes to OUTPUT_DIR, emptied first, laid out as CONFIG's
# ../records would be: the incident records, the learned aim map
# (aim_map.json) and any test shots' files (test-shots/); nothing is
# written beside CONFIG.
set -euo pipefail
if [[ $# -ne 3 ]]; then
  echo "usage: $0 BIN_DIR CONFIG OUTPUT_DIR" >&2
  exit 2
fi
bin_dir="$1"
config="$2"
output_dir="$3"
rm -rf "$output_dir"
exec "$bin_dir/firetrackd" --config "$config" --exit-after-incident --sim-speed 4 \
  --records "$output_dir" --aim-map-file "$output_dir/aim_map.json" \
  --test-shots-directory "$output_dir/test-shots"
