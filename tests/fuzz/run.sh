#!/usr/bin/env bash
# Bounded libFuzzer run of the loaders (issue 8):
#   tests/fuzz/run.sh [TOTAL_SECONDS=60] [BUILD_DIR=build-asan]
# Builds fuzz_obj, fuzz_scene, fuzz_image and fuzz_mesh (PLY/OFF) with clang +
# ASan/UBSan in BUILD_DIR (the `./quickstart.sh sanitize` build; configured
# here if it is not), then runs each for TOTAL_SECONDS/4 on a scratch copy of the seed
# corpus (tests/fuzz/corpus/<target>; the checked-in corpus is not touched).
# Exit 1 when a fuzzer found a crash, leak, timeout or OOM: the input is in
# BUILD_DIR/fuzz/<target>/, and belongs in tests/fuzz/regressions/<target>/
# (replayed by test_fuzz_corpus in every build) once the bug is fixed.
set -uo pipefail
cd "$(dirname "$0")/../.."
total=${1:-60}
build=${2:-build-asan}
source scripts/setup.sh
if ! grep -q "SUBDISP_BUILD_FUZZERS:BOOL=ON" "$build/CMakeCache.txt" 2>/dev/null; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja $SUBDISP_SANITIZE_CMAKE_ARGS >/dev/null || exit 1
fi
cmake --build "$build" --target fuzz_obj fuzz_scene fuzz_image fuzz_mesh -j"$(nproc)" >/dev/null || exit 1

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:intercept_tls_get_addr=0  # see quickstart.sh sanitize
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
each=$(( total / 4 > 1 ? total / 4 : 1 ))
status=0
for t in obj scene image mesh; do
  work="$build/fuzz/$t"
  rm -rf "$work" && mkdir -p "$work/corpus"
  cp tests/fuzz/corpus/$t/* "$work/corpus/"
  start=$(date +%s)
  "$build/tests/fuzz/fuzz_$t" -max_total_time="$each" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" >"$work/log" 2>&1
  rc=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log" | grep -o '[0-9]*$')
  found=$(ls "$work" | grep -E '^(crash|leak|timeout|oom|slow-unit)-' || true)
  echo "fuzz_$t: ${runs:-?} inputs in $(( $(date +%s) - start )) s, corpus $(ls "$work/corpus" | wc -l) files, exit $rc"
  if [ "$rc" -ne 0 ] || [ -n "$found" ]; then
    status=1
    echo "fuzz_$t FOUND A PROBLEM: $found"
    grep -E 'ERROR|SUMMARY|fuzz contract' "$work/log" | head -5
    echo "  reproduce: $build/tests/fuzz/fuzz_$t $work/${found%%$'\n'*}"
  fi
done
exit $status
