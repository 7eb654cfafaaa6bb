#!/usr/bin/env bash
# CI's short fuzzing (docs/fuzzing.md), after the release tests: builds only
# the `fuzz` preset's fuzzers and what they link (clang 14, libFuzzer,
# ASan + UBSan), then runs the tests labelled `fuzz` there: each target's
# seeds and regressions replayed, and FIRETRACK_FUZZ_SECONDS (15) of
# fuzzing per target. Skipped with FIRETRACK_FUZZ_CI=0, or where clang 14
# or its libFuzzer is missing (tools/install-deps.sh installs both).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

if [[ "${FIRETRACK_FUZZ_CI:-1}" == 0 ]]; then
  echo "fuzz-ci: skipped (FIRETRACK_FUZZ_CI=0)"
  exit 0
fi
if ! command -v clang++-14 >/dev/null ||
  [[ ! -f "$(clang++-14 --print-runtime-dir)/libclang_rt.fuzzer-x86_64.a" ]]; then
  echo "fuzz-ci: skipped (no clang++-14 with libFuzzer: tools/install-deps.sh installs it)"
  exit 0
fi

cd "$here"
cmake --preset fuzz >&2
cmake --build --preset fuzz --target fuzzers -j "$(nproc)" >&2
ctest --preset fuzz -L fuzz -j "$(nproc)"
