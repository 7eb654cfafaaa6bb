#!/usr/bin/env bash
# tools/pass-switch.sh and the passes that use it: on by default, off on
# purpose only with a reason that the output repeats, and off without a
# reason a failure. The scripts return before building anything when off.
set -uo pipefail
source_dir="$1"
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# shellcheck source=tools/pass-switch.sh
source "$source_dir/tools/pass-switch.sh"

output="$(unset FIRETRACK_ASAN_CI; pass_switch asan FIRETRACK_ASAN_CI)"
status=$?
[[ $status == 0 && -z "$output" ]] || fail "unset: status $status, output '$output' (want 0, nothing)"

output="$(FIRETRACK_ASAN_CI=1 pass_switch asan FIRETRACK_ASAN_CI)"
status=$?
[[ $status == 0 ]] || fail "FIRETRACK_ASAN_CI=1: status $status (want 0)"

output="$(FIRETRACK_ASAN_CI=0 FIRETRACK_ASAN_CI_WHY= pass_switch asan FIRETRACK_ASAN_CI)"
status=$?
[[ $status == 2 ]] || fail "off, no reason: status $status (want 2)"
[[ "$output" == *FIRETRACK_ASAN_CI_WHY* ]] || fail "off, no reason: '$output' does not name the variable for the reason"

output="$(FIRETRACK_ASAN_CI=0 FIRETRACK_ASAN_CI_WHY="a timing of the release pass" \
  pass_switch asan FIRETRACK_ASAN_CI)"
status=$?
[[ $status == 1 ]] || fail "off with a reason: status $status (want 1)"
[[ "$output" == *"on purpose"*"a timing of the release pass"* ]] ||
  fail "off with a reason: '$output' does not repeat the reason"

# The scripts themselves, switched off, never reach their builds.
for pass in asan fuzz; do
  variable="FIRETRACK_${pass^^}_CI"
  script="$source_dir/tools/$pass-ci.sh"
  output="$(env "$variable=0" "${variable}_WHY=" bash "$script" 2>&1)"
  status=$?
  [[ $status == 1 ]] || fail "$pass-ci.sh off without a reason: exit $status (want 1): $output"
  output="$(env "$variable=0" "${variable}_WHY=checking the switch" bash "$script" 2>&1)"
  status=$?
  [[ $status == 0 && "$output" == *"checking the switch"* ]] ||
    fail "$pass-ci.sh off on purpose: exit $status, output '$output' (want 0 and the reason)"
done

if ((failures)); then
  echo "$failures check(s) failed"
  exit 1
fi
echo "every switch check passed"
