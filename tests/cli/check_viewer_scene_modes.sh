#!/usr/bin/env bash
# subdisp-view with a scene whose render.mode is one of render's debug views.
set -eu
view=$1; models=$2; out=$3
rm -rf "$out"; mkdir -p "$out"
scene() { printf '{"mesh": "%s/opensubdiv/catmark_cube.obj", "render": {"mode": "%s"}}\n' "$models" "$1" >"$out/$1.json"; }
for m in rates normals bogus; do scene $m; done
run() { set +e; "$view" --scene "$out/$1.json" --size 64x36 --frames 1 --stats "$out/$1.stats.json" >/dev/null 2>"$out/$1.err"; echo $?; set -e; }
[ "$(run rates)" = 0 ] || { echo "rates: exit"; cat "$out/rates.err"; exit 1; }
[ ! -s "$out/rates.err" ] || { echo "rates: stderr"; cat "$out/rates.err"; exit 1; }
/usr/bin/python3 -c "
import json, sys; j = json.load(open(sys.argv[1])); assert (j['mode'], j['heat']) == ('displaced', 'rates'), (j['mode'], j['heat'])" "$out/rates.stats.json"
[ "$(run normals)" = 0 ] || { echo "normals: exit"; cat "$out/normals.err"; exit 1; }
grep -qxF "subdisp-view: warning: $out/normals.json: render mode 'normals' is one of render's debug views, not the viewer's: showing displaced" "$out/normals.err" \
    || { echo "normals: stderr"; cat "$out/normals.err"; exit 1; }
[ "$(run bogus)" = 1 ] || { echo "bogus: exit"; exit 1; }
grep -qxF "subdisp-view: $out/bogus.json: 'render.mode' is 'bogus'; it must be displaced, parallax, normal, flat or a debug view (normals, tangents, uv, rates)" "$out/bogus.err" \
    || { echo "bogus: stderr"; cat "$out/bogus.err"; exit 1; }
set +e; "$view" --mesh "$models/opensubdiv/catmark_cube.obj" --mode parallax --frames 1 2>"$out/noscene.err" >/dev/null; set -e
grep -qxF "subdisp-view: parallax mode needs a height map (give --height FILE or a scene with height.map)" "$out/noscene.err" \
    || { echo "no scene: stderr"; cat "$out/noscene.err"; exit 1; }
echo "scene debug modes ok"
