#!/usr/bin/env bash
# Quick start, second command: set-up, then the tests through ctest, pass by
# pass (docs/reliability.md#ci):
#   release  the release build and every test in it (the fuzz seeds'
#            replays included);
#   asan     ASan + UBSan (tools/asan-ci.sh): the unit tests, the fuzz
#            replays and the representative hil subset, building only what
#            they run; with --full every test;
#   fuzz     short fuzzing under clang (tools/fuzz-ci.sh), with --full only.
#
#   tools/test.sh           the release and asan passes (what CI runs)
#   tools/test.sh --full    all three, the asan pass over every test
#   tools/test.sh ARGS...   ARGS go to the release ctest (e.g. -L unit), and
#                           only the release tests run
#
# Each pass says what it ran. A pass that cannot run, or whose selection
# finds no test, fails the script. A pass is switched off on purpose with
# FIRETRACK_ASAN_CI=0 or FIRETRACK_FUZZ_CI=0 and a reason in
# FIRETRACK_ASAN_CI_WHY or FIRETRACK_FUZZ_CI_WHY, which the summary repeats;
# switched off without a reason, the run fails (tools/pass-switch.sh).
# Ends with ccache's statistics and the closing "N passed, N failed" line.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=tools/pass-switch.sh
source "$here/tools/pass-switch.sh"
full=0
if [[ "${1:-}" == --full ]]; then
  full=1
  shift
  if [[ $# -gt 0 ]]; then
    echo "usage: tools/test.sh [--full | CTEST-ARGUMENTS...]" >&2
    exit 2
  fi
fi

# This run's ccache hits and misses, apart from the cache's totals.
own_stats_log=0
if command -v ccache >/dev/null && [[ -z "${CCACHE_STATSLOG:-}" ]]; then
  CCACHE_STATSLOG="$(mktemp)"
  export CCACHE_STATSLOG
  own_stats_log=1
fi

summary=()
passed=0
failed=0
skipped=0
counted=0
started=$SECONDS

say() {
  summary+=("$1")
  echo "test.sh: $1"
}

finish() {
  local status=$?
  echo
  if ((status == 0)); then
    echo "test.sh: done in $((SECONDS - started)) s:"
  else
    echo "test.sh: FAILED (exit status $status) after $((SECONDS - started)) s:"
  fi
  for line in "${summary[@]}"; do echo "  $line"; done
  if command -v ccache >/dev/null; then
    if [[ -s "${CCACHE_STATSLOG:-}" ]]; then
      echo "ccache, this run's compilations:"
      ccache --show-log-stats | sed 's/^/  /'
      ((own_stats_log)) && rm -f "$CCACHE_STATSLOG"
    fi
    echo "ccache, the whole cache ($(ccache -k cache_dir), at most $(ccache -k max_size)):"
    ccache -s | sed 's/^/  /'
  fi
  if ((counted)); then
    echo "test.sh: $passed passed, $failed failed, $skipped skipped"
  fi
  exit "$status"
}
trap finish EXIT

# Runs one pass's command, its output shown, and counts the tests of the
# ctest run in it; says what it ran, how long it took and how many passed.
run_pass() {
  local name="$1" what="$2"
  shift 2
  local log status=0 pass_started=$SECONDS
  log="$(mktemp)"
  "$@" 2>&1 | tee "$log" || status=$?
  local total failures skips built why
  total="$(sed -n 's/.* tests failed out of \([0-9]*\)$/\1/p' "$log" | tail -n 1)"
  failures="$(sed -n 's/.* \([0-9]*\) tests failed out of [0-9]*$/\1/p' "$log" | tail -n 1)"
  skips="$(grep -cE '^[[:space:]]*[0-9]+ - .* \(Skipped\)$' "$log" || true)"
  built="$(sed -n 's/^build\.sh: [^ ]*: \(built .* in [0-9]* s\)$/\1/p' "$log" | tail -n 1)"
  why="$(grep -m 1 -E '^[a-z-]+: cannot run' "$log" || true)"
  rm -f "$log"
  total="${total:-0}"
  failures="${failures:-0}"
  counted=1
  passed=$((passed + total - failures - skips))
  failed=$((failed + failures))
  skipped=$((skipped + skips))
  local outcome="$((SECONDS - pass_started)) s in all"
  ((status == 0)) || outcome+=": FAILED (exit status $status)${why:+: $why}"
  say "$name: $what: $total tests, $failures failed, $skips skipped${built:+; $built}; $outcome"
  return "$status"
}

build_started=$SECONDS
build_dir="$("$here/tools/build.sh" release)"
say "release: built everything in $((SECONDS - build_started)) s"
if [[ $# -gt 0 ]]; then
  run_pass release "ctest $*" ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" \
    --no-tests=error "$@"
  say "asan: not run: ctest arguments are for the release tests only"
  say "fuzz: not run: ctest arguments are for the release tests only"
  exit 0
fi
run_pass release "every test" ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" \
  --no-tests=error

switch=0
switched="$(pass_switch asan FIRETRACK_ASAN_CI)" || switch=$?
if ((switch == 2)); then
  say "$switched"
  exit 1
elif ((switch == 1)); then
  say "$switched"
elif ((full)); then
  run_pass asan "every test" "$here/tools/asan-ci.sh" --full
else
  run_pass asan "labels unit (not incident), fuzz, hil_subset" "$here/tools/asan-ci.sh"
fi

if ((!full)); then
  say "fuzz: not in the default run, on purpose: its clang build and 15 s per target would take CI past its 35-minute budget (tools/test.sh --full fuzzes)"
elif ! switched="$(pass_switch fuzz FIRETRACK_FUZZ_CI)"; then
  say "$switched"
  [[ "$switched" == *"on purpose"* ]] || exit 1
else
  run_pass fuzz "label fuzz, 15 s of fuzzing per target" "$here/tools/fuzz-ci.sh"
fi
