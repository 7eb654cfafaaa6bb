#!/usr/bin/env bash
# The soak run of docs/reliability.md: firetrackd through 24 simulated hours
# of alarms (one an hour, every second one a fire), chattering alarm lines
# and BMS polling, as fast as the simulation runs (about an hour here).
# Memory flat and cycle times without drift, or it fails. Extra arguments go
# to firetrack-soak (e.g. --hours 4, --keep DIR).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$("$here/tools/build.sh" release)"
exec "$build_dir/bin/firetrack-soak" --hours 24 "$@"
