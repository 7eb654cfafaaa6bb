#!/usr/bin/env bash
# Quick start, second command: set-up, then every test through ctest: the
# release build's, then the same tests under ASan + UBSan (tools/asan-ci.sh),
# then short fuzzing under clang (tools/fuzz-ci.sh). Exits non-zero on any
# failure. Extra arguments go to the release ctest only (e.g. -L unit), and
# then the other two passes are left out.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$("$here/tools/build.sh" release)"
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" "$@"
if [[ $# -eq 0 ]]; then
  "$here/tools/asan-ci.sh"  # FIRETRACK_ASAN_CI=0 skips it
  "$here/tools/fuzz-ci.sh"  # FIRETRACK_FUZZ_CI=0 skips it
fi
