#!/usr/bin/python3
"""Plots and a summary for `subdisp accuracy` results.

usage: plot_accuracy.py results.csv OUTDIR

Writes OUTDIR/error_vs_vertices.png, error_vs_time.png, hausdorff_vs_vertices.png
(in view), hausdorff_whole_vs_vertices.png (one panel per scene/view, one curve
per method, log-log) and OUTDIR/summary.md: per view, the vertices each method
needs to reach a measured max error of 1 px (log-log interpolation between the
two runs that bracket 1 px), the ratios adaptive/uniform and
adaptive/edge-length, and the first uniform run that is within 1 px (an actual
run, no interpolation) with the times of both.
"""
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METHODS = {
    "adaptive": ("subdisp adaptive (tolerance px)", "C0", "o"),
    "uniform": ("uniform Bfr 2^L", "C1", "s"),
    "edge_length": ("edge-length dicing (px)", "C2", "^"),
    "far_uniform": ("Far uniform + Limit", "C3", "x"),
}


def load(path):
    rows = []
    with open(path) as f:
        for r in csv.DictReader(f):
            for k in ("param", "vertices", "triangles", "tess_ms", "rule_ms", "max_error_px", "mean_error_px",
                      "p99_error_px", "hausdorff_rel", "hausdorff_in_view_rel"):
                r[k] = float(r[k])
            rows.append(r)
    return rows


def vertices_at(points, target=1.0):
    """points: [(vertices, max_error)]. The vertices where the curve first
    reaches target, and what that number is: "at" (interpolated in log-log
    between the runs either side), "at most" (the coarsest run, or the first
    run with an error of 0, is already within target: fewer may do), "more
    than" (no run reaches it)."""
    pts = sorted(points)
    if not pts:
        return float("nan"), "more than"
    if pts[0][1] <= target:
        return pts[0][0], "at most"
    for (v0, e0), (v1, e1) in zip(pts, pts[1:]):
        if e1 <= target < e0:
            if e1 <= 0:
                return v1, "at most"
            t = (math.log(e0) - math.log(target)) / (math.log(e0) - math.log(e1))
            return math.exp(math.log(v0) + t * (math.log(v1) - math.log(v0))), "at"
    return pts[-1][0], "more than"


def format_count(v, kind):
    return {"at": f"{v:,.0f}", "at most": f"<= {v:,.0f}", "more than": f"> {v:,.0f} (not reached)"}[kind]


def format_ratio(a, v, kind):
    """a / (the count at 1 px), bounded the other way round from the count."""
    return {"at": f"{a / v:.3f}", "at most": f">= {a / v:.3f}", "more than": f"< {a / v:.3f}"}[kind]


def panels(rows, x, y, xlabel, ylabel, path, filt=lambda r: True):
    views = sorted({(r["scene"], r["view"]) for r in rows}, key=lambda k: (k[0], k[1]))
    n = len(views)
    cols = min(3, n)
    nrows = (n + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(5.2 * cols, 4.0 * nrows), squeeze=False)
    for i, (scene, view) in enumerate(views):
        ax = axes[i // cols][i % cols]
        for m, (label, color, marker) in METHODS.items():
            pts = sorted((r[x], r[y]) for r in rows
                         if r["scene"] == scene and r["view"] == view and r["method"] == m and filt(r)
                         and r[x] > 0 and r[y] > 0)
            if pts:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=marker, color=color, label=label, lw=1.2, ms=4)
        if y == "max_error_px":
            ax.axhline(1.0, color="grey", lw=0.8, ls="--")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(f"{scene} / {view}")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
    for j in range(n, nrows * cols):
        axes[j // cols][j % cols].axis("off")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    rows = load(sys.argv[1])
    out = sys.argv[2]
    os.makedirs(out, exist_ok=True)
    panels(rows, "vertices", "max_error_px", "vertices", "measured max error (px)",
           os.path.join(out, "error_vs_vertices.png"))
    panels(rows, "tess_ms", "max_error_px", "tessellation time (ms, median)", "measured max error (px)",
           os.path.join(out, "error_vs_time.png"))
    # Object-space Hausdorff against the dense reference: of the parts in the
    # view (what a screen-space rule is for), and of the whole object (which
    # for the adaptive rule is bounded by the culled, rate-1 patches).
    panels(rows, "vertices", "hausdorff_in_view_rel", "vertices", "Hausdorff in view / bbox diagonal",
           os.path.join(out, "hausdorff_vs_vertices.png"), filt=lambda r: r["hausdorff_in_view_rel"] >= 0)
    panels(rows, "vertices", "hausdorff_rel", "vertices", "Hausdorff, whole object / bbox diagonal",
           os.path.join(out, "hausdorff_whole_vs_vertices.png"), filt=lambda r: r["hausdorff_rel"] >= 0)

    by_view = defaultdict(list)
    for r in rows:
        by_view[(r["scene"], r["view"])].append(r)
    lines = ["| scene / view | adaptive @1px | uniform @1px | edge-length @1px | adaptive/uniform | adaptive/edge-length "
             "| first uniform run <= 1 px | adaptive ms (rule + tess) | that uniform run's ms |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for (scene, view), rs in sorted(by_view.items()):
        ad = [r for r in rs if r["method"] == "adaptive" and r["param"] == 1.0]
        if not ad:
            continue
        va = ad[0]["vertices"]
        ok_a = ad[0]["max_error_px"] <= 1.0
        uni = sorted((r for r in rs if r["method"] == "uniform"), key=lambda r: r["vertices"])
        vu, ok_u = vertices_at([(r["vertices"], r["max_error_px"]) for r in uni])
        ve, ok_e = vertices_at([(r["vertices"], r["max_error_px"]) for r in rs if r["method"] == "edge_length"])
        first = next((r for r in uni if r["max_error_px"] <= 1.0), None)

        fmt = format_count

        def ratio(v, kind):
            return format_ratio(va, v, kind)

        run = (f"L{first['param']:.0f}: {first['vertices']:,.0f} ({first['max_error_px']:.2f} px; ratio "
               f"{va / first['vertices']:.3f})" if first else "none")
        lines.append(f"| {scene} / {view} | {va:,.0f}{'' if ok_a else ' (max > 1 px!)'} | {fmt(vu, ok_u)} | "
                     f"{fmt(ve, ok_e)} | {ratio(vu, ok_u)} | {ratio(ve, ok_e)} | {run} | "
                     f"{ad[0]['rule_ms']:.0f} + {ad[0]['tess_ms']:.0f} | "
                     f"{first['tess_ms']:.0f} |" if first else
                     f"| {scene} / {view} | {va:,.0f}{'' if ok_a else ' (max > 1 px!)'} | {fmt(vu, ok_u)} | "
                     f"{fmt(ve, ok_e)} | {ratio(vu, ok_u)} | {ratio(ve, ok_e)} | none | "
                     f"{ad[0]['rule_ms']:.0f} + {ad[0]['tess_ms']:.0f} | - |")
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
