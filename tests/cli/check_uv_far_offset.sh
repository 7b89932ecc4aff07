#!/usr/bin/env bash
# A uv_transform offset of 1e6 periods on a repeat-wrapped height map gives
# the tessellation of offset 0: whole periods change no texel. (At 1e6 the
# texel cells saturated, every sample read one texel, and the displacement
# vanished: 2,155 vertices, the undisplaced count, for 4,420.)
set -eu
cli=$1; data=$2; out=$3
rm -rf "$out"; mkdir -p "$out"
for s in near_offset far_offset; do
    "$cli" tessellate --scene "$data/uv/$s.json" --size 320x180 --stats "$out/$s.json" >/dev/null
done
"$cli" tessellate --scene "$data/uv/near_offset.json" --size 320x180 --height-scale 0 --stats "$out/flat.json" >/dev/null 2>&1
/usr/bin/python3 - "$out" <<'PY'
import json, sys, os
load = lambda n: json.load(open(os.path.join(sys.argv[1], n + ".json")))
near, far, flat = load("near_offset"), load("far_offset"), load("flat")
print("vertices: offset 0", near["vertices"], "offset 1e6", far["vertices"], "undisplaced", flat["vertices"])
assert far["vertices"] == near["vertices"], (far["vertices"], near["vertices"])
assert abs(far["max_error_px"] - near["max_error_px"]) < 1e-3, (far["max_error_px"], near["max_error_px"])
assert near["vertices"] > 1.2 * flat["vertices"], "the displacement should need more vertices than the flat surface"
PY
echo "offset of 1e6 periods: the same tessellation"
