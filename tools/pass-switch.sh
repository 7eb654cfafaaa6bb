#!/usr/bin/env bash
# Sourced by tools/test.sh, tools/asan-ci.sh and tools/fuzz-ci.sh: whether a
# pass was switched off, and on purpose. A pass is off when its variable
# (FIRETRACK_ASAN_CI, FIRETRACK_FUZZ_CI) is 0; it is off on purpose only
# with a reason in <variable>_WHY, which the output repeats. Off without a
# reason fails the run, so that a pass cannot vanish from a green run
# (docs/reliability.md#ci).
#
#   pass_switch NAME VARIABLE   prints nothing and returns 0 when the pass
#                               is to run; prints what was switched off and
#                               why and returns 1 when off on purpose;
#                               prints the missing reason and returns 2
#                               when off without one.
pass_switch() {
  local name="$1" variable="$2"
  local value="${!variable:-1}"
  local why_variable="${variable}_WHY"
  local why="${!why_variable:-}"
  if [[ "$value" != 0 ]]; then
    return 0
  fi
  if [[ -n "$why" ]]; then
    echo "$name: switched off on purpose by $variable=0: $why"
    return 1
  fi
  echo "$name: switched off by $variable=0 with no reason: set $why_variable to say why, or the run fails"
  return 2
}
