#!/usr/bin/env bash
# subdisp-view scripted, under Xvfb (tests/cli/with_xvfb.sh runs this):
#  1. with the panel and 2. without it, orbiting 6 frames: the screenshot
#     without the panel equals a headless `subdisp render` of the same camera
#     and LOD settings (the model is there, where the renderer puts it), its
#     coverage is neither empty nor full, and the panel/HUD change the pixels
#     inside their rectangles and nowhere else; the HUD is beside the panel,
#     and inside it in a window too narrow for both or too short for it;
#  3. frozen LOD: one tessellation for the whole orbit (camera moves do not
#     re-dice; the unfrozen run does), and the dicing frustum is drawn;
#  4. dropped files: a bad mesh and a missing file give messages in the UI
#     (not a crash; the model stays; the scripted run exits 1), a good mesh
#     replaces the model;
#  5. a window resized after the first frame: the screenshot and the dicing
#     camera take the new size;
#  6. the GPU backend (--backend gpu): the screenshot equals `subdisp render
#     --backend gpu` of the same camera with the same triangle count, and the
#     orbit started no CPU tessellation after the first (patches follow the
#     camera by themselves).
set -eu
view=$1; cli=$2; scene=$3; out=$4; data=$5; models=$6
mkdir -p "$out"
rm -f "$out"/*.png "$out"/*.json
common=(--scene "$scene" --size 480x270 --tolerance 4 --max-rate 16 --msaa 1)
# subdisp render with the final camera of a viewer run's --stats JSON ($1),
# the common flags and the rest of the arguments.
render_as() {
  local cam eye target up fov
  cam=$(/usr/bin/python3 -c "
import json,sys; c=json.load(open(sys.argv[1]))['camera']; f=lambda v: ','.join(repr(x) for x in v)
print(f(c['eye']), f(c['target']), f(c['up']), repr(c['fov']))" "$1")
  read -r eye target up fov <<< "$cam"
  shift
  "$cli" render "${common[@]}" --eye "$eye" --target "$target" --up "$up" --fov "$fov" "$@"
}
"$view" "${common[@]}" --frames 6 --orbit 5 --screenshot "$out/panel.png" --stats "$out/panel.json"
"$view" "${common[@]}" --frames 6 --orbit 5 --no-panel --screenshot "$out/plain.png" --stats "$out/plain.json"
# A window too narrow for the HUD beside the panel: the HUD goes into it.
"$view" --scene "$scene" --size 320x240 --tolerance 4 --max-rate 16 --msaa 1 --frames 3 --screenshot "$out/narrow.png" --stats "$out/narrow.json"
# ... and one wide enough but too short for the wrapped HUD (it was cut off,
# "LOD frozen" with it).
"$view" --scene "$scene" --size 460x240 --tolerance 4 --max-rate 16 --msaa 1 --frames 4 --freeze --screenshot "$out/short.png" --stats "$out/short.json"
render_as "$out/plain.json" \
  --out "$out/ref.png" --mask "$out/ref_mask.png" > /dev/null
"$view" "${common[@]}" --frames 6 --orbit 10 --freeze --no-panel --screenshot "$out/frozen.png" --stats "$out/frozen.json"
# (a scripted run that met errors exits 1, with its screenshot and stats)
rc=0
"$view" "${common[@]}" --frames 3 --no-panel --drop "$data/bad/nan_coordinate.obj" --drop "$out/nonexistent.png" \
  --screenshot "$out/bad_drop.png" --stats "$out/bad_drop.json" || rc=$?
[ "$rc" -eq 1 ] || { echo "bad drops: exit code $rc, expected 1"; exit 1; }
"$view" "${common[@]}" --frames 3 --no-panel --drop "$models/opensubdiv/catmark_cube.obj" \
  --screenshot "$out/cube_drop.png" --stats "$out/cube_drop.json"

"$view" "${common[@]}" --frames 4 --no-panel --resize 400x300 --screenshot "$out/resized.png" --stats "$out/resized.json"

"$view" "${common[@]}" --frames 6 --orbit 5 --no-panel --backend gpu --gpu-edge-px 4 \
  --screenshot "$out/gpu.png" --stats "$out/gpu.json"
render_as "$out/gpu.json" --backend gpu --gpu-edge-px 4 \
  --out "$out/ref_gpu.png" > "$out/ref_gpu.txt"

PYTHONPATH="$(dirname "$0")" /usr/bin/python3 - "$out" <<'PY'
import json, sys, os
out = sys.argv[1]
from pngread import png
def rgb(img, x, y):
    w, h, ch, rows = img
    return tuple(rows[y][x*ch:x*ch+3])
def stats(name): return json.load(open(os.path.join(out, name + ".json")))
W, H = 480, 270
plain, panel, ref = (png(os.path.join(out, n + ".png")) for n in ("plain", "panel", "ref"))
mask = png(os.path.join(out, "ref_mask.png"))
for n, img in (("plain", plain), ("panel", panel), ("ref", ref)):
    assert img[:2] == (W, H), (n, img[:2])
px = [(x, y) for y in range(H) for x in range(W)]
fg = [mask[3][y][x * mask[2]] >= 128 for x, y in px]
cover = sum(fg) / len(px)
assert 0.05 < cover < 0.95, ("model coverage in the reference", cover)
# 1. The viewer shows what the renderer shows for that camera.
def difference(a, b):
    """Mean max-channel difference (of 255) and the share of pixels off by > 8."""
    diffs = [max(abs(p - q) for p, q in zip(rgb(a, x, y), rgb(b, x, y))) for x, y in px]
    return sum(diffs) / len(diffs), sum(d > 8 for d in diffs) / len(diffs)
mean, big = difference(plain, ref)
print(f"viewer vs headless render: mean max-channel diff {mean:.3f}/255, {100*big:.3f}% of pixels off by > 8")
assert mean < 1.0 and big < 0.005, (mean, big)
# ... and the model is not the background: foreground and background colours differ.
def meancol(sel):
    s = [rgb(plain, x, y) for (x, y), k in zip(px, fg) if k == sel]
    return [sum(c[i] for c in s) / len(s) for i in range(3)]
mf, mb = meancol(True), meancol(False)
assert max(abs(a - b) for a, b in zip(mf, mb)) > 10, ("model indistinguishable from the background", mf, mb)
# 2. The panel and HUD: inside their rectangles the pixels change, outside they do not.
s = stats("panel")
assert s["panel_visible"] and s["framebuffer"] == [W, H], s
def inside(r, x, y): return r[0] <= x < r[0] + r[2] and r[1] <= y < r[1] + r[3]
pr, hr = s["panel"], s["hud"]
assert pr[2] > 100 and pr[3] > 100 and hr[2] > 50, (pr, hr)
# The HUD is beside the panel, not over it (it covered the panel's right
# part at 480x270), and inside the window.
def overlap(a, b): return a[0] < b[0] + b[2] and b[0] < a[0] + a[2] and a[1] < b[1] + b[3] and b[1] < a[1] + a[3]
assert not s["hud_in_panel"] and not overlap(pr, hr), (pr, hr)
assert hr[0] >= 6 and hr[1] >= 6 and hr[0] + hr[2] <= W - 6 and hr[1] + hr[3] <= H - 6, hr
for name in ("narrow", "short"):
    n = stats(name)
    assert n["hud_in_panel"] and n["hud"] == [0, 0, 0, 0] and n["panel"][2] > 100, (name, n["hud_in_panel"], n["hud"], n["panel"])
changed_in = [max(abs(a - b) for a, b in zip(rgb(panel, x, y), rgb(plain, x, y))) > 8
              for x, y in px if inside(pr, x, y)]
changed_out = [max(abs(a - b) for a, b in zip(rgb(panel, x, y), rgb(plain, x, y))) > 2
               for x, y in px if not inside(pr, x, y) and not inside(hr, x, y)]
fin, fout = sum(changed_in) / len(changed_in), sum(changed_out) / max(1, len(changed_out))
print(f"panel: {100*fin:.1f}% of its pixels differ from the picture; {100*fout:.3f}% elsewhere")
assert fin > 0.5 and fout < 0.002, (fin, fout)
p = stats("plain")
assert p["triangles"] > 0 and p["measured"] and p["frames"] >= 6 and p["jobs"], p
assert p["camera"]["width"] == W and p["camera"]["height"] == H
# Every orbit step asks for a new tessellation; the one shown is the last camera's.
assert p["requests_submitted"] >= 6 and p["jobs"][-1]["id"] == p["requests_submitted"], \
    (p["requests_submitted"], [j["id"] for j in p["jobs"]])
# 3. Frozen LOD: one tessellation, and yellow frustum lines in the picture.
fz = stats("frozen")
assert fz["frozen"] and fz["requests_submitted"] == 1 and len(fz["jobs"]) == 1, \
    (fz["frozen"], fz["requests_submitted"], len(fz["jobs"]))
frozen = png(os.path.join(out, "frozen.png"))
yellow = sum(1 for x, y in px if (lambda c: c[0] > 240 and 200 < c[1] < 250 and 90 < c[2] < 160)(rgb(frozen, x, y)))
assert yellow > 100, ("no frustum lines drawn", yellow)
# 4. Drops.
bd = stats("bad_drop")
errs = [m["text"] for m in bd["messages"] if m["error"]]
assert any("nan_coordinate.obj" in e for e in errs) and any("nonexistent.png: no such file" in e for e in errs), errs
assert bd["mesh"].endswith("catmark_torus.obj") and bd["triangles"] > 0, bd["mesh"]
cd = stats("cube_drop")
assert cd["mesh"].endswith("catmark_cube.obj") and cd["triangles"] > 0, cd["mesh"]
assert not [m for m in cd["messages"] if m["error"]], cd["messages"]
# 5. Resize.
rs = stats("resized")
assert png(os.path.join(out, "resized.png"))[:2] == (400, 300) and rs["framebuffer"] == [400, 300], rs["framebuffer"]
assert (rs["dicing_camera"]["width"], rs["dicing_camera"]["height"]) == (400, 300), rs["dicing_camera"]
# 6. GPU backend.
import re
g = stats("gpu")
assert g["backend"] == "gpu" and g["gpu_drawn"] and g["gpu_patches"] > 0, g
ref_tris = int(re.search(r"(\d+) triangles", open(os.path.join(out, "ref_gpu.txt")).read()).group(1))
assert g["gpu_primitives"] == ref_tris, (g["gpu_primitives"], ref_tris)
assert g["requests_submitted"] == 1, ("camera moves started CPU tessellations", g["requests_submitted"])
gpu, ref_gpu = png(os.path.join(out, "gpu.png")), png(os.path.join(out, "ref_gpu.png"))
mean, big = difference(gpu, ref_gpu)
print(f"viewer gpu vs subdisp render --backend gpu: {ref_tris} triangles, mean diff {mean:.3f}/255, {100*big:.3f}% > 8")
assert mean < 1.0 and big < 0.005, (mean, big)
print("viewer ok: screenshot matches the renderer, panel visible, frozen LOD, drops, resize, gpu backend")
PY
