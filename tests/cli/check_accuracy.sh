#!/usr/bin/env bash
set -eu
bin=$1; suite=$2; out=$3
rm -rf "$out"
"$bin" accuracy --suite "$suite" --quick --out "$out" --plots
for f in results.csv results.json error_vs_vertices.png error_vs_time.png hausdorff_vs_vertices.png hausdorff_whole_vs_vertices.png summary.md; do
  [ -s "$out/$f" ] || { echo "missing $out/$f"; exit 1; }
done
/usr/bin/python3 - "$out/results.csv" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
methods = {r["method"] for r in rows}
assert methods == {"adaptive", "uniform", "edge_length", "far_uniform"}, methods
ref = max(int(r["vertices"]) for r in rows)  # runs at least half as dense as the reference have no distance
for r in rows:
    for k in ("vertices", "tess_ms", "max_error_px", "mean_error_px", "p99_error_px"):
        v = float(r[k]); assert math.isfinite(v) and v >= 0, (k, r)
    for k in ("hausdorff_rel", "hausdorff_in_view_rel"):
        v = float(r[k]); assert math.isfinite(v) and (v >= 0 or v == -1), (k, r)
        assert v <= 1, (k, r)
    if int(r["vertices"]) * 8 < ref:
        assert float(r["hausdorff_rel"]) >= 0, r
    assert float(r["p99_error_px"]) <= float(r["max_error_px"]) + 1e-9, r
ad = [r for r in rows if r["method"] == "adaptive"]
for r in ad:
    assert float(r["max_error_px"]) <= float(r["param"]), r
uni = sorted((int(float(r["param"])), int(r["vertices"]), float(r["max_error_px"])) for r in rows if r["method"] == "uniform")
assert all(a[1] < b[1] for a, b in zip(uni, uni[1:])), uni
print("ok:", len(rows), "rows")
PY
