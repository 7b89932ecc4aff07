#!/usr/bin/python3
"""A/B of two (or more) builds of subdisp_bench on this noisy VM.

usage: bench_ab.py [--rounds N] [--concurrent | --pinned] [--counters a,b] FILTER BIN_A BIN_B ...

Alternating (default): each round runs every binary in turn with
--benchmark_repetitions=3; per benchmark and binary it prints the minimum and
the median of all repetitions (the VM switches between a fast and a slow
state within minutes, so the minimum is the steadier estimate).
--concurrent: every binary of a round runs at the same time (one core each
on this 2-core machine), so all of them see the same machine state; use it
with single-threaded benchmarks only.
--pinned: like --concurrent, but each binary pinned to a core of its own
(taskset) and the cores rotated every round, so that neither build keeps the
busier core. Put a benchmark that is the same code in both builds in the
filter (BfrEvaluateNaive) as the control, and read a ratio against the
control's: in two runs of 8 rounds the control's ratio was 1.006 and 0.974,
and that of TessellateDisplace/1 (a change under test) followed it within
0.5% both times, where the
alternating runs' minima drift by 5-10%. Single-threaded benchmarks, at most
one binary per core. It also prints each binary's median over the first's.
--counters: user counters to report besides real_time (e.g. ms_evaluate).

Builds to compare: e.g. a `git worktree add /tmp/wt-base <commit>` built with
-DSUBDISP_BUILD_RENDER=OFF -DSUBDISP_BUILD_VIEWER=OFF -DSUBDISP_BUILD_TESTS=OFF,
and the working tree's build/benchmarks/subdisp_bench."""
import argparse
import collections
import json
import os
import statistics
import subprocess
import sys


def run(binary, flt, core=None):
    pin = ["taskset", "-c", str(core)] if core is not None else []
    return subprocess.Popen(pin + [binary, f"--benchmark_filter={flt}", "--benchmark_repetitions=3",
                             "--benchmark_format=json"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("filter")
    ap.add_argument("binaries", nargs="+")
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument("--concurrent", action="store_true")
    ap.add_argument("--pinned", action="store_true")
    ap.add_argument("--counters", default="")
    a = ap.parse_args()
    if len(a.binaries) < 2:
        sys.exit("bench_ab.py: give at least two binaries to compare")
    cores = sorted(os.sched_getaffinity(0))  # the CPU ids this process may use
    if a.pinned and len(a.binaries) > len(cores):
        sys.exit(f"bench_ab.py: --pinned runs one binary per core: {len(a.binaries)} binaries, {len(cores)} cores")
    keys = ["real_time"] + [c for c in a.counters.split(",") if c]
    res = collections.defaultdict(list)
    for r in range(a.rounds):
        print(f"round {r + 1} of {a.rounds}", file=sys.stderr)
        if a.pinned:
            procs = [(b, run(b, a.filter, cores[(i + r) % len(cores)])) for i, b in enumerate(a.binaries)]
            outs = [(b, p.communicate()[0], p.returncode) for b, p in procs]
        elif a.concurrent:
            procs = [(b, run(b, a.filter)) for b in a.binaries]
            outs = [(b, p.communicate()[0], p.returncode) for b, p in procs]
        else:
            outs = []
            for b in a.binaries:
                p = run(b, a.filter)
                outs.append((b, p.communicate()[0], p.returncode))
        for b, out, rc in outs:
            if rc != 0:
                sys.exit(f"bench_ab.py: {b} exited with {rc}")
            for x in json.loads(out)["benchmarks"]:
                if x.get("run_type") == "iteration":
                    for k in keys:
                        if k in x:
                            res[(x["run_name"], k, b)].append(x[k])
    for name in sorted({k[0] for k in res}):
        for k in keys:
            cells = [f"{b}: min {min(res[(name, k, b)]):.3f} med {statistics.median(res[(name, k, b)]):.3f}"
                     for b in a.binaries if res[(name, k, b)]]
            if cells:
                print(f"{name} {k}  " + "  ".join(cells))
            if a.pinned and all(res[(name, k, b)] for b in a.binaries):
                base = statistics.median(res[(name, k, a.binaries[0])])
                print(f"{name} {k}  median / first's: " + "  ".join(
                    f"{statistics.median(res[(name, k, b)]) / base:.3f}" for b in a.binaries[1:]))


if __name__ == "__main__":
    main()
