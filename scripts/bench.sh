#!/usr/bin/env bash
# The full benchmark sweep behind docs/benchmarks.md and docs/performance.md
# (not a test: about 25 minutes on two cores, peak memory about 6 GB).
#   out/bench/accuracy720/  results.csv/json, plots, summary.md   (subdisp accuracy on benchmarks/accuracy_suite.json)
#   out/bench/hotpaths.json                                        (Google Benchmark micro-benchmarks)
#   out/bench/perf_table.md                                        (the ratios of docs/performance.md)
# ./quickstart.sh bench builds first (benchmarks are on by default); SUBDISP_BUILD=dir picks another build.
set -euo pipefail
cd "$(dirname "$0")/.."
B="${SUBDISP_BUILD:-build}"
mkdir -p out/bench
"$B/benchmarks/subdisp_bench" --benchmark_out=out/bench/hotpaths.json --benchmark_out_format=json \
  --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true
/usr/bin/python3 scripts/perf_table.py out/bench/hotpaths.json | tee out/bench/perf_table.md
"$B/src/apps/subdisp/subdisp" accuracy --suite benchmarks/accuracy_suite.json --out out/bench/accuracy720 --plots \
  --max-vertices 13e6 --far-max-vertices 2e6 --reference-vertices 1.4e7 --hausdorff-samples 100000 "$@"
echo "subdisp: wrote out/bench/accuracy720/, out/bench/hotpaths.json and out/bench/perf_table.md"
