#!/usr/bin/env bash
# Quick start, first command: set-up, then the main job on simulated hardware.
#
# The paper's test layout (robot at H = 25 m, a 0.5 m fire pan at (45,45) m,
# 63.6 m out): first the geometry of the layout, then one whole simulated
# incident through the real control code (alarm, scan, locate, aim with
# eq 8 and 9, water, the video closed loop, soak, verify) measured against
# the simulator's truth, and then the product itself: firetrackd on the
# simulated hardware through one incident, with its incident records.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# Only the three programs it runs, in the build folder tools/test.sh uses.
build_dir="$("$here/tools/build.sh" release firetrack-calibrate firetrack-sim firetrackd)"
config="$here/config/sim.toml"
echo "The paper's layout, H = 25 m, config $config"
echo "Scan stop: camera at theta2 = 72 deg, theta1 = 3 deg past each fire's azimuth."
echo
"$build_dir/bin/firetrack-calibrate" layout --config "$config" --table --scan-theta2 72 \
  --fire 15,15 --fire 25,25 --fire 35,35 --fire 45,45
echo
scenario="$here/scenarios/paper_45_45.toml"
record_dir="$build_dir/demo-record"
echo "A simulated incident: $scenario (progress below, then the report)"
"$build_dir/bin/firetrack-sim" --scenario "$scenario" --config "$config" --json \
  --record "$record_dir"
echo
echo "Pictures of the incident are in $record_dir:"
echo "  topdown.png          the fire and where the water landed over time, seen from above"
echo "  fire1_detected.png   the IR frame when the fire was confirmed"
echo "  fire1_first_shot.png the visible frame when the first shot had landed"
echo "  fire1_on_target.png  the visible frame once the water was on the fire"
echo
records_dir="$build_dir/demo-incidents"
echo "firetrackd on simulated hardware ($config), the same incident at 4 times real time;"
echo "watch it live at http://127.0.0.1:8081/ (the live view, docs/liveview.md) while it runs;"
echo "its log (journald's form) below:"
"$here/tools/demo-daemon.sh" "$build_dir/bin" "$config" "$records_dir"
summary="$(find "$records_dir" -mindepth 2 -maxdepth 2 -name summary.json | sort | tail -n 1)"
incident="$(dirname "$summary")"
echo
echo "Its records are in $records_dir: the learned aim map (aim_map.json) and the incident"
echo "record $incident:"
echo "  events.jsonl    every event, one JSON object a line: alarm, detection, aim, valve, corrections"
echo "  summary.json    the outcome:"
sed 's/^/    /' "$incident/summary.json"
echo "  snapshot-*.png  the camera at detection and every few seconds of spraying, annotated:"
ls "$incident" | grep '^snapshot-' | sed 's/^/    /'
