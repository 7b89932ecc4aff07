#!/usr/bin/env python3
"""scripts/plot_accuracy.py's vertex count at 1 px, for summary.md: an
interpolated count only between a run above and a run within 1 px; a
coarsest run already within it is an upper bound ("<="; it was printed as
the count), and none within it a lower one."""
import importlib.util, math, sys

spec = importlib.util.spec_from_file_location("plot_accuracy", sys.argv[1])
pa = importlib.util.module_from_spec(spec)
spec.loader.exec_module(pa)

v, kind = pa.vertices_at([(2087, 0.348)])
assert (v, kind) == (2087, "at most"), (v, kind)
assert pa.format_count(v, kind) == "<= 2,087" and pa.format_ratio(1000, v, kind) == ">= 0.479"
v, kind = pa.vertices_at([(4000, 0.5), (1000, 2.0)])  # (unsorted) halfway in log-log: 2000
assert kind == "at" and abs(v - 2000) < 1e-6, (v, kind)
assert pa.format_count(v, kind) == "2,000"
v, kind = pa.vertices_at([(1000, 2.0), (4000, 1.5)])
assert (v, kind) == (4000, "more than") and pa.format_count(v, kind) == "> 4,000 (not reached)"
assert pa.format_ratio(1000, v, kind) == "< 0.250"
v, kind = pa.vertices_at([(1000, 2.0), (4000, 0.0)])  # an error of 0 cannot be interpolated in log
assert (v, kind) == (4000, "at most"), (v, kind)
v, kind = pa.vertices_at([])
assert math.isnan(v) and kind == "more than"
print("ok")
