#!/usr/bin/env bash
# A longer fuzzing run (docs/fuzzing.md):
#   tools/fuzz.sh TARGET [SECONDS] [libFuzzer options...]
#   tools/fuzz.sh config 3600
#   tools/fuzz.sh all 600       # each target in turn, 600 s each
# Builds the `fuzz` preset's fuzzer, then fuzzes on one core over
# build/fuzz/fuzz-corpus/TARGET (kept between runs, so that a run goes on
# from the last one), reading the seeds and the regressions in tests/fuzz.
# A crash's input lands in build/fuzz/fuzz-artifacts/TARGET/; reproduce it
# with build/fuzz/bin/fuzz_TARGET FILE, and keep it in
# tests/fuzz/regressions/TARGET/ once fixed.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
targets=(config scenario bms_request can_frames v4l2_frames flame_detector landing_detector)

if [[ $# -lt 1 ]]; then
  echo "usage: $0 TARGET|all [SECONDS] [libFuzzer options...]; targets: ${targets[*]}" >&2
  exit 2
fi
target="$1"
seconds="${2:-600}"
shift $(($# < 2 ? $# : 2))
if [[ "$target" == all ]]; then
  chosen=("${targets[@]}")
elif [[ " ${targets[*]} " == *" $target "* ]]; then
  chosen=("$target")
else
  echo "fuzz: unknown target '$target'; targets: ${targets[*]}" >&2
  exit 2
fi

cd "$here"
cmake --preset fuzz >/dev/null
fuzzers=()
for name in "${chosen[@]}"; do fuzzers+=("fuzz_$name"); done
cmake --build --preset fuzz --target "${fuzzers[@]}" -j "$(nproc)"

build="$here/build/fuzz"
if symbolizer=$(command -v llvm-symbolizer-14 || command -v /usr/lib/llvm-14/bin/llvm-symbolizer); then
  export ASAN_SYMBOLIZER_PATH="$symbolizer"
fi
status=0
for name in "${chosen[@]}"; do
  corpus="$build/fuzz-corpus/$name"
  artifacts="$build/fuzz-artifacts/$name"
  mkdir -p "$corpus" "$artifacts"
  read_only=("$here/tests/fuzz/corpus/$name")
  [[ -d "$here/tests/fuzz/regressions/$name" ]] && read_only+=("$here/tests/fuzz/regressions/$name")
  echo "fuzz: $name for $seconds s over $corpus" >&2
  if ! "$build/bin/fuzz_$name" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=5 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "$@" "$corpus" "${read_only[@]}"; then
    echo "fuzz: $name found a problem; its input is in $artifacts" >&2
    status=1
  fi
done
exit "$status"
