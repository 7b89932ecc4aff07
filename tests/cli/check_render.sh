#!/usr/bin/env bash
# subdisp render end to end: the default scene in every mode at a small size
# (capped rates, so it runs in seconds on llvmpipe). Each PNG is decoded
# (python's zlib; no imaging library needed) and checked: right size, the
# torus visible (centre differs from the corner), the mask both 0 and 255,
# the depth EXR written, the stats JSON and the stdout timing line.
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
/usr/bin/python3 - "$out" <<'PY'
import json, struct, sys, zlib, os
out = sys.argv[1]
def png(path):
    d = open(path, "rb").read()
    assert d[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, w = 8, b"", None
    while pos < len(d):
        n, = struct.unpack(">I", d[pos:pos+4]); typ = d[pos+4:pos+8]; body = d[pos+8:pos+8+n]; pos += 12 + n
        if typ == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8, (path, depth)
            ch = {0: 1, 2: 3, 4: 2, 6: 4}[ctype]
        elif typ == b"IDAT": idat += body
    raw = zlib.decompress(idat); stride = w * ch; rows = []; prev = bytearray(stride); i = 0
    for y in range(h):
        f = raw[i]; line = bytearray(raw[i+1:i+1+stride]); i += 1 + stride
        for x in range(stride):
            a = line[x-ch] if x >= ch else 0; b = prev[x]; c = prev[x-ch] if x >= ch else 0
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 2: line[x] = (line[x] + b) & 255
            elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c; pa, pb, pc = abs(p-a), abs(p-b), abs(p-c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line); prev = line
    return w, h, ch, rows
names = ["displaced", "parallax_offset", "parallax_steep", "parallax_pom", "normal", "flat",
         "normals", "tangents", "uv", "rates", "wireframe"]
for n in names:
    w, h, ch, rows = png(os.path.join(out, n + ".png"))
    assert (w, h) == (96, 54), (n, w, h)
    px = lambda x, y: tuple(rows[y][x*ch:(x+1)*ch])
    centre, corner = px(48, 27), px(1, 1)
    assert centre != corner, (n, "torus not visible", centre, corner)
w, h, ch, rows = png(os.path.join(out, "mask.png"))
vals = set(v for r in rows for v in r)
assert 0 in vals and 255 in vals, ("mask needs background and surface", sorted(vals)[:5])
assert rows[27][48 * ch] == 255 and rows[1][1 * ch] == 0, "mask: surface at the centre, background in the corner"
s = json.load(open(os.path.join(out, "stats.json")))
assert s["width"] == 96 and s["height"] == 54 and s["triangles"] > 0 and s["draw_ms"] >= 0, s
print("render outputs ok:", len(names), "pictures, mask, depth, stats")
PY
