#!/usr/bin/env bash
# Set-up shared by the quick-start commands: dependencies, then configure and
# build one preset (default: release), everything or only the targets named:
#   tools/build.sh [PRESET [TARGET...]]
# Prints the build folder last (stdout); the rest goes to stderr.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
preset="${1:-release}"
shift $(($# > 0 ? 1 : 0))
targets=("$@")
cd "$here"
tools/install-deps.sh >&2
cmake --preset "$preset" >&2
started=$SECONDS
if [[ ${#targets[@]} -gt 0 ]]; then
  cmake --build --preset "$preset" -j "$(nproc)" --target "${targets[@]}" >&2
  what="${targets[*]}"
else
  cmake --build --preset "$preset" -j "$(nproc)" >&2
  what="everything"
fi
echo "build.sh: $preset: built $what in $((SECONDS - started)) s" >&2
echo "$here/build/$preset"
