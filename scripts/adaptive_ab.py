#!/usr/bin/env python3
"""Vertices, measured error and time of the adaptive rule, two builds side by side.

Runs `subdisp tessellate --scene S --tolerance T --stats` for every bundled
scene and tolerance with each build, alternating, and prints one row per
(scene, tolerance): vertices, max error (px), passes and total_ms of each,
and the vertex ratio. Usage:

  scripts/adaptive_ab.py BASE_SUBDISP NEW_SUBDISP [--tolerances 0.5,1,2] [--no-measure]
"""
import argparse
import glob
import json
import os
import statistics
import subprocess
import sys
import tempfile


def run(exe, scene, tol, extra):
    with tempfile.NamedTemporaryFile(suffix=".json") as f:
        p = subprocess.run([exe, "tessellate", "--scene", scene, "--tolerance", str(tol), "--stats", f.name] + extra,
                           capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"{exe}: {scene}: {p.stderr.strip()}")
        return json.load(open(f.name))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("base")
    ap.add_argument("new")
    ap.add_argument("--tolerances", default="0.5,1,2")
    ap.add_argument("--no-measure", action="store_true")
    a = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    scenes = sorted(glob.glob(os.path.join(root, "models", "*.json")))
    extra = ["--no-measure"] if a.no_measure else []
    ratios, times = [], [[], []]
    print("| scene | tolerance | vertices before → after | max error before / after (px) | passes | total ms | ratio |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for s in scenes:
        for t in [float(x) for x in a.tolerances.split(",")]:
            b = run(a.base, s, t, extra)
            n = run(a.new, s, t, extra)
            r = n["vertices"] / b["vertices"]
            ratios.append(r)
            times[0].append(b["total_ms"])
            times[1].append(n["total_ms"])
            err = lambda d: "%.3f" % d["max_error_px"] if "max_error_px" in d else "-"
            print(f"| {os.path.basename(s)} | {t:g} | {b['vertices']:,} → {n['vertices']:,} | {err(b)} / {err(n)} "
                  f"| {b['refine_iterations']} / {n['refine_iterations']} | {b['total_ms']:.0f} / {n['total_ms']:.0f} | {r:.3f} |")
    print(f"\nvertex ratio: mean {statistics.mean(ratios):.3f}, min {min(ratios):.3f}, max {max(ratios):.3f}; "
          f"total time ratio {sum(times[1]) / sum(times[0]):.3f}")


if __name__ == "__main__":
    main()
