#!/usr/bin/env bash
# subdisp render end to end: the default scene in every mode at a small size
# (capped rates, so it runs in seconds on llvmpipe). Each PNG is decoded
# (Pillow, tests/cli/pngread.py) and checked: right size, the torus visible
# (centre differs from the corner), every picture different from every other
# (an ignored --mode or --parallax would repeat one), the mask both 0 and
# 255, the depth EXR written, the stats JSON and the stdout timing line.
set -eu
bin=$1; scene=$2; out=$3
mkdir -p "$out"
common=(--scene "$scene" --size 96x54 --max-rate 8 --no-measure --msaa 2)
run() {  # name, extra args...
  local name=$1; shift
  line=$("$bin" render "${common[@]}" --out "$out/$name.png" "$@")
  echo "$line"
  echo "$line" | grep -qE '^render .* 96x54 msaa [0-9]+: [0-9]+ triangles, tessellate [0-9]+ ms, draw [0-9]+ ms' \
    || { echo "unexpected stdout: $line"; exit 1; }
}
run displaced --mask "$out/mask.png" --depth "$out/depth.exr" --stats "$out/stats.json"
for p in offset steep pom; do run "parallax_$p" --mode parallax --parallax "$p"; done
for m in normal flat normals tangents uv rates; do run "$m" --mode "$m"; done
run wireframe --mode flat --wireframe --base-rate 4
"$bin" render "${common[@]}" --out "$out/linear.exr" > /dev/null
test -s "$out/depth.exr" && test -s "$out/linear.exr"
PYTHONPATH="$(dirname "$0")" /usr/bin/python3 - "$out" <<'PY'
import json, sys, os
out = sys.argv[1]
from pngread import png
names = ["displaced", "parallax_offset", "parallax_steep", "parallax_pom", "normal", "flat",
         "normals", "tangents", "uv", "rates", "wireframe"]
pictures = {}
for n in names:
    w, h, ch, rows = png(os.path.join(out, n + ".png"))
    assert (w, h) == (96, 54), (n, w, h)
    px = lambda x, y: tuple(rows[y][x*ch:(x+1)*ch])
    centre, corner = px(48, 27), px(1, 1)
    assert centre != corner, (n, "torus not visible", centre, corner)
    pictures[n] = b"".join(rows)
for i, a in enumerate(names):
    for b in names[i + 1:]:
        assert pictures[a] != pictures[b], (a, b, "the same picture: a mode or variant was ignored")
w, h, ch, rows = png(os.path.join(out, "mask.png"))
vals = set(v for r in rows for v in r)
assert 0 in vals and 255 in vals, ("mask needs background and surface", sorted(vals)[:5])
assert rows[27][48 * ch] == 255 and rows[1][1 * ch] == 0, "mask: surface at the centre, background in the corner"
s = json.load(open(os.path.join(out, "stats.json")))
assert s["width"] == 96 and s["height"] == 54 and s["triangles"] > 0 and s["draw_ms"] >= 0, s
print("render outputs ok:", len(names), "pictures, mask, depth, stats")
PY
