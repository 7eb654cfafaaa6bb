#!/usr/bin/env bash
# CI's sanitizer pass (docs/reliability.md#ci), after the release tests, in
# the `asan` preset: AddressSanitizer with LeakSanitizer and
# UndefinedBehaviorSanitizer (-fno-sanitize-recover=all: the first report
# fails its test).
#   tools/asan-ci.sh         builds the target sanitizer_pass only and runs
#                            the tests labelled unit, fuzz (the seeds'
#                            replays) or hil_subset (tests/hil/CMakeLists.txt)
#   tools/asan-ci.sh --full  builds everything and runs every test
# Further arguments go to ctest. FIRETRACK_ASAN_CI=0 switches it off (and
# it says so).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
full=0
if [[ "${1:-}" == --full ]]; then
  full=1
  shift
fi

if [[ "${FIRETRACK_ASAN_CI:-1}" == 0 ]]; then
  echo "asan-ci: switched off by FIRETRACK_ASAN_CI=0: no test ran under the sanitizers"
  exit 0
fi
cd "$here"
if [[ $full == 1 ]]; then
  echo "asan-ci: every test under ASan + UBSan (build/asan)"
  tools/build.sh asan >/dev/null
  selection=()
else
  echo "asan-ci: the unit tests, the fuzz replays and the hil subset under ASan + UBSan (build/asan)"
  tools/build.sh asan sanitizer_pass >/dev/null
  selection=(-L '^(unit|fuzz|hil_subset)$')
fi
started=$SECONDS
ctest --preset asan -j "$(nproc)" "${selection[@]}" "$@"
echo "asan-ci: ctest took $((SECONDS - started)) s"
