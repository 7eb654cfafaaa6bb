#!/usr/bin/env bash
# CI's sanitizer pass (docs/reliability.md), after the release tests: every
# test again, built with AddressSanitizer and UndefinedBehaviorSanitizer in
# the `asan` preset (-fno-sanitize-recover=all: the first report fails its
# test; LeakSanitizer on). Skipped with FIRETRACK_ASAN_CI=0. Extra arguments
# go to ctest.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

if [[ "${FIRETRACK_ASAN_CI:-1}" == 0 ]]; then
  echo "asan-ci: skipped (FIRETRACK_ASAN_CI=0)"
  exit 0
fi
"$here/tools/build.sh" asan >/dev/null
cd "$here"
ctest --preset asan -j "$(nproc)" "$@"
