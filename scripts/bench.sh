#!/usr/bin/env bash
# The full benchmark sweep behind docs/benchmarks.md and docs/performance.md (not a test: tens of minutes).
#   out/bench/accuracy/   results.csv/json, plots, summary.md   (subdisp accuracy on benchmarks/accuracy_suite.json)
#   out/bench/hotpaths.json                                       (Google Benchmark micro-benchmarks)
set -euo pipefail
cd "$(dirname "$0")/.."
B="${SUBDISP_BUILD:-build}"
mkdir -p out/bench
"$B/src/apps/subdisp/subdisp" accuracy --suite benchmarks/accuracy_suite.json --out out/bench/accuracy --plots \
  --max-vertices "${SUBDISP_BENCH_MAX_VERTICES:-2000000}" "$@"
"$B/benchmarks/subdisp_bench" --benchmark_out=out/bench/hotpaths.json --benchmark_out_format=json
echo "subdisp: wrote out/bench/accuracy/ and out/bench/hotpaths.json"
