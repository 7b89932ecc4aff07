#!/usr/bin/python3
"""Markdown table of a `subdisp silhouette` report.csv (per view: displaced and the
parallax/normal methods against the reference).  usage: silhouette_table.py report.csv"""
import csv
import sys

rows = list(csv.DictReader(open(sys.argv[1])))
views = []
for r in rows:
    if r["view"] not in views:
        views.append(r["view"])
methods = []
for r in rows:
    if r["method"] not in methods:
        methods.append(r["method"])
print("| view | " + " | ".join(f"{m} IoU / Hausdorff px" for m in methods) + " |")
print("|---|" + "---:|" * len(methods))
for v in views:
    cells = []
    for m in methods:
        r = next(x for x in rows if x["view"] == v and x["method"] == m)
        cells.append(f"{float(r['iou']):.5f} / {float(r['hausdorff_px']):.2f}")
    print(f"| {v} | " + " | ".join(cells) + " |")
worst = {m: (min(float(x["iou"]) for x in rows if x["method"] == m),
             max(float(x["hausdorff_px"]) for x in rows if x["method"] == m)) for m in methods}
print()
print("Worst over all views: " + "; ".join(f"{m} IoU {w[0]:.5f}, Hausdorff {w[1]:.2f} px" for m, w in worst.items()))
