#!/usr/bin/env bash
# CI's short fuzzing (docs/fuzzing.md), part of tools/test.sh --full: builds
# only the `fuzz` preset's fuzzers and what they link (clang 14, libFuzzer,
# ASan + UBSan), then runs the tests labelled `fuzz` there: each target's
# seeds and regressions replayed, and FIRETRACK_FUZZ_SECONDS (15) of
# fuzzing per target. FIRETRACK_FUZZ_CI=0 switches it off, on purpose
# only with a reason in FIRETRACK_FUZZ_CI_WHY (it fails without one);
# where clang 14 or its libFuzzer is missing it fails (tools/install-deps.sh
# installs both).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# shellcheck source=tools/pass-switch.sh
source "$here/tools/pass-switch.sh"
switch=0
pass_switch fuzz-ci FIRETRACK_FUZZ_CI || switch=$?
((switch == 0)) || exit $((switch == 1 ? 0 : 1))
cd "$here"
tools/install-deps.sh >&2
if ! command -v clang++-14 >/dev/null ||
  [[ ! -f "$(clang++-14 --print-runtime-dir)/libclang_rt.fuzzer-x86_64.a" ]]; then
  echo "fuzz-ci: cannot run: no clang++-14 with libFuzzer (tools/install-deps.sh installs it);" \
    "FIRETRACK_FUZZ_CI=0 switches the fuzzing off" >&2
  exit 1
fi

echo "fuzz-ci: the fuzz targets' seeds replayed and each fuzzed for a while under clang (build/fuzz)"
tools/build.sh fuzz fuzzers >/dev/null
started=$SECONDS
ctest --preset fuzz -L fuzz -j "$(nproc)" --no-tests=error
echo "fuzz-ci: ctest took $((SECONDS - started)) s"
