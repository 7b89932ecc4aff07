#!/usr/bin/env bash
# accuracy --suite whose second scene fails (its mesh is missing): one error
# line naming the file, exit code 1, and results.csv / results.json keep the
# rows of the scene before it (the work done was lost).
set -u
bin=$1; data=$2; out=$3
rm -rf "$out"
"$bin" accuracy --suite "$data/bad/suite_second_scene_missing_mesh.json" --quick --max-vertices 2000 \
    --far-max-vertices 2000 --hausdorff-samples 0 --out "$out" >/dev/null 2>"$out.err"
rc=$?
[ "$rc" = 1 ] || { echo "exit code $rc, expected 1"; cat "$out.err"; exit 1; }
grep -v '^subdisp: warning:' "$out.err" | grep -qE 'no_such_mesh\.obj: no such file$' || { echo "stderr:"; cat "$out.err"; exit 1; }
/usr/bin/python3 - "$out" <<'PY'
import csv, json, os, sys
rows = list(csv.DictReader(open(os.path.join(sys.argv[1], "results.csv"))))
scenes = {r["scene"] for r in rows}
assert scenes == {"cube_plate"}, scenes
assert any(r["method"] == "adaptive" for r in rows) and any(r["method"] == "uniform" for r in rows), rows
j = json.load(open(os.path.join(sys.argv[1], "results.json")))
assert len(j["rows"]) == len(rows), (len(j["rows"]), len(rows))
print("partial results kept:", len(rows), "rows of cube_plate")
PY
