#!/usr/bin/env bash
# CI's sanitizer pass (docs/reliability.md#ci), after the release tests, in
# the `asan` preset: AddressSanitizer with LeakSanitizer and
# UndefinedBehaviorSanitizer (-fno-sanitize-recover=all: the first report
# fails its test).
#   tools/asan-ci.sh         builds the target sanitizer_pass only and runs
#                            the tests labelled unit, fuzz (the seeds'
#                            replays) or hil_subset (tests/hil/CMakeLists.txt),
#                            but not those labelled incident
#   tools/asan-ci.sh --full  builds everything and runs every test
# Further arguments go to ctest. FIRETRACK_ASAN_CI=0 switches it off, on
# purpose only with a reason in FIRETRACK_ASAN_CI_WHY (it fails without
# one); either way it says so. A selection that finds no test fails.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
full=0
if [[ "${1:-}" == --full ]]; then
  full=1
  shift
fi

# shellcheck source=tools/pass-switch.sh
source "$here/tools/pass-switch.sh"
switch=0
pass_switch asan-ci FIRETRACK_ASAN_CI || switch=$?
((switch == 0)) || exit $((switch == 1 ? 0 : 1))
cd "$here"
if [[ $full == 1 ]]; then
  echo "asan-ci: every test under ASan + UBSan (build/asan)"
  tools/build.sh asan >/dev/null
  selection=()
else
  echo "asan-ci: the unit tests, the fuzz replays and the hil subset under ASan + UBSan (build/asan)"
  tools/build.sh asan sanitizer_pass >/dev/null
  # incident: whole incidents through a started firetrackd, 20 to 80 s each
  # here (tests/CMakeLists.txt); the release pass runs them.
  selection=(-L '^(unit|fuzz|hil_subset)$' -LE '^incident$')
fi
started=$SECONDS
ctest --preset asan -j "$(nproc)" --no-tests=error "${selection[@]}" "$@"
echo "asan-ci: ctest took $((SECONDS - started)) s"
