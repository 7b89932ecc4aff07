#!/usr/bin/env bash
# Seeds and refreshes ctest's scheduling data (issue: CI time).
#
# ctest -j starts the tests with the largest recorded cost first, reading the
# costs from BUILD/Testing/Temporary/CTestCostData.txt, which it writes after
# every run. A fresh clone (CI) has none, so ctest starts the tests in the
# order they were declared and the slowest ones (the viewer under Xvfb, the
# sanitized tolerance sweeps: 20-45 s each) can start last, with the other
# core idle while they finish. tests/ctest_costs/<suite>.txt keeps the costs
# of the tests that took a second or more in one run; quickstart.sh copies it
# into a build that has no cost data of its own yet, and ctest replaces it
# with the measured costs after its first run. Stale or missing names are
# harmless: an unknown test has cost 0 and runs after the listed ones.
#
#   scripts/ctest_costs.sh seed BUILD SUITE     (quickstart.sh calls this)
#   scripts/ctest_costs.sh update BUILD SUITE   (after a full ctest run in BUILD)
# SUITE: test (./quickstart.sh test) or sanitize (./quickstart.sh sanitize).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
verb=${1:-}; build=${2:-}; suite=${3:-}
if [[ -z "$verb" || -z "$build" || ! "$suite" =~ ^(test|sanitize)$ ]]; then
  echo "usage: $0 seed|update BUILD test|sanitize" >&2
  exit 2
fi
data="$build/Testing/Temporary/CTestCostData.txt"
seed="$root/tests/ctest_costs/$suite.txt"
case "$verb" in
  seed)
    if [[ ! -e "$data" && -e "$seed" ]]; then
      mkdir -p "$(dirname "$data")"
      cp "$seed" "$data"
    fi
    ;;
  update)
    [[ -e "$data" ]] || { echo "$0: $data: no cost data (run ctest in $build first)" >&2; exit 1; }
    # name runs cost, up to the '---' line (the failed tests follow it)
    awk '$0 == "---" { exit } NF == 3 && $3 >= 1.0 { print $1, 1, $3 }' "$data" | sort -k3,3 -g -r > "$seed.tmp"
    echo "---" >> "$seed.tmp"
    mv "$seed.tmp" "$seed"
    echo "$seed: $(($(wc -l < "$seed") - 1)) tests of 1 s or more"
    ;;
  *) echo "usage: $0 seed|update BUILD test|sanitize" >&2; exit 2 ;;
esac
