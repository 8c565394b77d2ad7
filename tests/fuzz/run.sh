#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in their own build directory and runs each for
# N seconds (default 30), starting from the seed corpus in tests/fuzz/corpus/<target>/.
# New inputs go to $BUILD/fuzz-work/<target>/ (the checked-in corpus is never modified).
# Prints libFuzzer's final statistics (executions per second, coverage) per target.
#   usage: tests/fuzz/run.sh [SECONDS] [TARGET...]      TARGET: scene | ltlf
#   env:   RSC_FUZZ_BUILD=dir (default: <repo>/build-fuzz), RSC_FUZZ_JOBS=2
set -euo pipefail
seconds=${1:-30}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(scene ltlf)
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${RSC_FUZZ_BUILD:-$root/build-fuzz}
jobs=${RSC_FUZZ_JOBS:-2}

CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DRSC_FUZZ=ON -DRSC_BUILD_TESTS=OFF -DRSC_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" --target $(printf 'fuzz_%s ' "${targets[@]}") -j"$jobs"

status=0
for t in "${targets[@]}"; do
  work=$build/fuzz-work/$t
  mkdir -p "$work" "$build/fuzz-artifacts/$t"
  log=$build/fuzz-$t.log
  echo "== fuzz_$t for ${seconds}s"
  if ! "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -dict="$root/tests/fuzz/$t.dict" \
      -artifact_prefix="$build/fuzz-artifacts/$t/" "$work" "$root/tests/fuzz/corpus/$t" >"$log" 2>&1; then
    echo "fuzz_$t FOUND A PROBLEM (see $log and $build/fuzz-artifacts/$t/):"
    tail -n 40 "$log"
    status=1
  fi
  grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -n 1 || true
  grep -E '^stat::(number_of_executed_units|average_exec_per_sec|new_units_added|peak_rss_mb)' "$log" || true
done
exit $status
