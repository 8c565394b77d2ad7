#!/usr/bin/env bash
# Fresh machine to a full test run: installs packages, builds (Release), runs every test
# with CTest. Options:
#   --fuzz  then build the libFuzzer targets with clang and run each for a bounded time;
#   --full  --fuzz, and before it a rebuild with AddressSanitizer + UndefinedBehaviorSanitizer
#           (-O1) running the whole suite again (what CI runs: .ci/run).
# Other arguments go to ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
full=0
fuzz=0
args=()
for a in "$@"; do
  case "$a" in
    --full) full=1; fuzz=1 ;;
    --fuzz) fuzz=1 ;;
    *) args+=("$a") ;;
  esac
done
JOBS=${RSC_JOBS:-$(nproc)}
t0=$(date +%s)
bash scripts/setup.sh
echo "== include check"
bash scripts/check_includes.sh
bash scripts/build.sh
echo "== tests (Release)"
(cd "${RSC_BUILD_DIR:-build}" && ctest --output-on-failure -j "$JOBS" -E '^fuzz\.' "${args[@]}")
echo "== release build and tests took $(( $(date +%s) - t0 )) s"
if [ $full -eq 1 ]; then
t1=$(date +%s)
echo "== tests under AddressSanitizer + UndefinedBehaviorSanitizer"
RSC_BUILD_DIR=build-asan bash scripts/build.sh -DRSC_SANITIZE=ON -DRSC_BUILD_BENCH=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1"
# Leak checking on, with the third-party suppressions of tests/lsan.supp (docs/hardening.md).
(cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
   LSAN_OPTIONS="suppressions=$PWD/../tests/lsan.supp:print_suppressions=0" \
   UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
   ctest --output-on-failure -j "$JOBS" -E '^fuzz\.' "${args[@]}")
echo "== sanitizer build and tests took $(( $(date +%s) - t1 )) s"
fi
[ $fuzz -eq 1 ] || exit 0

t2=$(date +%s)
echo "== fuzzing (libFuzzer, bounded)"
gen=(); command -v ninja >/dev/null && gen=(-G Ninja)
CC=clang CXX=clang++ cmake -S . -B build-fuzz "${gen[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRSC_FUZZ=ON \
  -DRSC_BUILD_BENCH=OFF > /dev/null
cmake --build build-fuzz -j "$JOBS" --target fuzz_scene fuzz_ltlf fuzz_rstrat rsc_runtime_sample
(cd build-fuzz && ctest --output-on-failure -R '^fuzz\.')
# Executions per second and coverage of each target (libFuzzer's -print_final_stats).
log=build-fuzz/Testing/Temporary/LastTest.log
if [ -f "$log" ]; then
  awk '/^[0-9]+\/[0-9]+ Test: fuzz\./ { t = $3 }
       /stat::number_of_executed_units/ { n[t] = $2 }
       /stat::average_exec_per_sec/ { e[t] = $2 }
       /DONE .*cov:/ { for (i = 1; i <= NF; ++i) if ($i == "cov:") c[t] = $(i + 1) }
       END { for (t in n) printf "   %-12s %8d runs  %6d exec/s  cov %s\n", t, n[t], e[t], c[t] }' "$log" | sort
fi
echo "== fuzzing took $(( $(date +%s) - t2 )) s"
