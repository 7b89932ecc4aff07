#!/usr/bin/env bash
# subdisp silhouette with the hardware-tessellation backend (--methods gpu)
# on llvmpipe: the default scene at 160x90, one view. The GPU's displaced
# outline must match the dense reference about as well as the CPU's
# adaptive displacement does, and far better than the undisplaced base with
# normal mapping; the report counts the triangles the GPU generated, and the
# side-by-side picture gets a fifth panel for it. Then `render --backend gpu`.
set -eu
bin=$1; scene=$2; out=$3
rm -rf "$out"
"$bin" silhouette --scene "$scene" --size 160x90 --views 1 --no-extra-views \
    --methods displaced,pom,normal,gpu --reference-factor 2 --max-rate 32 --msaa 1 --out "$out"
PYTHONPATH="$(dirname "$0")" /usr/bin/python3 - "$out" <<'PY'
import json, sys, os
from pngread import png
out = sys.argv[1]
r = json.load(open(os.path.join(out, "report.json")))
m = {x["method"]: x for x in r["views"][0]["methods"]}
gpu, disp, normal = m["gpu"], m["displaced"], m["normal"]
assert gpu["triangles"] > 2048, gpu          # at least one quad per patch of the 2048-patch cage
assert gpu["iou"] > 0.99, gpu
assert gpu["iou"] > normal["iou"], (gpu["iou"], normal["iou"])
assert gpu["sym_diff_px"] * 2 < normal["sym_diff_px"], (gpu["sym_diff_px"], normal["sym_diff_px"])
assert abs(gpu["iou"] - disp["iou"]) < 0.01, (gpu["iou"], disp["iou"])
w, h, ch, rows = png(os.path.join(out, "side_by_side_turn000.png"))
assert (w, h) == (5 * 160, 90), (w, h)   # reference, displaced, pom, gpu, heat map
print("silhouette gpu ok: iou", round(gpu["iou"], 5), "triangles", gpu["triangles"],
      "| cpu displaced", round(disp["iou"], 5), "| normal map", round(normal["iou"], 5))
PY
# subdisp render --backend gpu: the stdout line counts the GPU's triangles.
line=$("$bin" render --scene "$scene" --size 96x54 --msaa 1 --backend gpu --out "$out/gpu.png" --stats "$out/gpu.json")
echo "$line"
echo "$line" | grep -qE '^render displaced 96x54 msaa 1: [1-9][0-9]* triangles, .*\(gpu backend' \
    || { echo "unexpected stdout: $line"; exit 1; }
# Its --stats: the GPU's triangles, and no vertex count (it said 0).
/usr/bin/python3 -c "
import json, sys; j = json.load(open(sys.argv[1]))
assert j['backend'] == 'gpu' and j['vertices'] is None and j['triangles'] > 0, j" "$out/gpu.json"
test -s "$out/gpu.png"
if "$bin" render --scene "$scene" --size 96x54 --backend gpu --wireframe --out "$out/x.png" 2> "$out/err.txt"; then
    echo "--backend gpu --wireframe should fail"; exit 1
fi
grep -q 'no wireframe' "$out/err.txt"
