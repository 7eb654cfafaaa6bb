#!/usr/bin/env bash
# Quick start, second command: set-up, then every test through ctest.
# Exits non-zero on any failure. Extra arguments go to ctest (e.g. -L unit).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$("$here/tools/build.sh" release)"
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" "$@"
"$here/tools/fuzz-ci.sh"  # short fuzzing under clang; FIRETRACK_FUZZ_CI=0 skips it
