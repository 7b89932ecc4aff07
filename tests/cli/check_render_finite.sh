#!/usr/bin/env bash
# check_render_finite.sh SUBDISP CUBE_OBJ OUTDIR: texel values beyond the
# half-float range the renderer stores its textures in (an HDR sun of 70000 in
# the environment, a float albedo of 1e5) render finite pixels (they used to be
# stored as Inf and shade as Inf * 0 = NaN); and a picture that cannot be
# written (a .png on /dev/full) is an error, not success.
set -euo pipefail
subdisp=$1; cube=$2; out=$3
rm -rf "$out"; mkdir -p "$out"
# PFM: "PF" (RGB), width height, -1 (little-endian), then rows of floats.
/usr/bin/python3 - "$out" <<'PY'
import struct, sys
d = sys.argv[1]
def pfm(path, w, h, value, hot=None):
    with open(path, "wb") as f:
        f.write(b"PF\n%d %d\n-1.0\n" % (w, h))
        for i in range(w * h):
            v = hot if hot is not None and i == w * h // 2 else value
            f.write(struct.pack("<3f", v, v, v))
pfm(f"{d}/env.pfm", 64, 32, 1.0, hot=70000.0)
pfm(f"{d}/albedo.pfm", 4, 4, 1.0e5)
PY
printf '{"mesh": "%s", "material": {"albedo": "albedo.pfm"},\n "environment": {"type": "equirect", "file": "env.pfm", "background": true}}\n' "$cube" > "$out/scene.json"
"$subdisp" render --scene "$out/scene.json" --size 64x48 --msaa 1 --out "$out/r.exr" >/dev/null
stats=$(oiiotool --stats "$out/r.exr")
echo "$stats" | grep -E "NanCount|InfCount"
echo "$stats" | grep -qE "NanCount: 0 0 0" || { echo "NaN pixels"; exit 1; }
echo "$stats" | grep -qE "InfCount: 0 0 0" || { echo "Inf pixels"; exit 1; }
ln -sf /dev/full "$out/full.png"
if err=$("$subdisp" render --scene "$out/scene.json" --size 16x16 --msaa 1 --out "$out/full.png" 2>&1 >/dev/null); then
  echo "writing to /dev/full reported success"; exit 1
fi
echo "$err" | grep -qE "^subdisp: .*full\.png: write failed" || { echo "unexpected message: $err"; exit 1; }
echo "finite pixels; /dev/full refused: $err"
