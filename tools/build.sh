#!/usr/bin/env bash
# Set-up shared by the quick-start commands: dependencies, then configure and
# build one preset (default: release). Prints the build folder last.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
preset="${1:-release}"
cd "$here"
tools/install-deps.sh >&2
cmake --preset "$preset" >&2
cmake --build --preset "$preset" -j "$(nproc)" >&2
echo "$here/build/$preset"
