#!/usr/bin/env bash
# An output that names one of the scene's environment maps (a sphere map's
# file, a cube face) or a viewer --env-* file is refused before any work,
# and the map is left as it was. The maps are copies: a regression would
# overwrite them, not the bundled ones.
set -eu
cli=$1; viewer=$2; models=$3; out=$4
rm -rf "$out"; mkdir -p "$out"
# (PNG copies: the outputs must be of a format render and the viewer write)
cp "$models/spot/spot_texture.png" "$out/sphere.png"
for f in px nx py ny pz nz; do cp "$models/spot/spot_texture.png" "$out/$f.png"; done
cat > "$out/sphere.json" <<JSON
{"mesh": "$models/opensubdiv/catmark_cube.obj", "environment": {"type": "sphere", "file": "sphere.png"}}
JSON
cat > "$out/cube.json" <<JSON
{"mesh": "$models/opensubdiv/catmark_cube.obj",
 "environment": {"type": "cube", "files": ["px.png", "nx.png", "py.png", "ny.png", "pz.png", "nz.png"]}}
JSON
sum() { md5sum "$out"/*.png; }
before=$(sum)
expect() {  # $1 = regex of the one stderr line; the rest: the command
    local re=$1; shift
    set +e; "$@" >"$out/stdout" 2>"$out/stderr"; rc=$?; set -e
    if [ "$rc" != 1 ] || [ "$(wc -l <"$out/stderr")" != 1 ] || ! grep -Eq "$re" "$out/stderr"; then
        echo "FAIL (rc $rc): $*"; cat "$out/stderr"; exit 1
    fi
}
expect 'sphere\.png: --out is the environment map: writing it would replace the input' \
    "$cli" render --scene "$out/sphere.json" --size 32x18 --out "$out/sphere.png"
expect 'sphere\.png: --mask is the environment map' \
    "$cli" render --scene "$out/sphere.json" --size 32x18 --out "$out/r.png" --mask "$out/sphere.png"
expect "nz\\.png: --out is the environment's -Z face" \
    "$cli" render --scene "$out/cube.json" --size 32x18 --out "$out/nz.png"
if [ -x "$viewer" ]; then
    expect 'py\.png: --screenshot is an --env-cube face' \
        "$viewer" --mesh "$models/opensubdiv/catmark_cube.obj" --frames 1 --screenshot "$out/py.png" \
        --env-cube "$out/px.png,$out/nx.png,$out/py.png,$out/ny.png,$out/pz.png,$out/nz.png"
    expect 'sphere\.png: --stats is the --env-sphere map' \
        "$viewer" --mesh "$models/opensubdiv/catmark_cube.obj" --frames 1 --stats "$out/sphere.png" --env-sphere "$out/sphere.png"
fi
[ "$before" = "$(sum)" ] || { echo "FAIL: an environment map changed"; exit 1; }
echo "outputs naming environment maps refused, maps unchanged"
