#!/usr/bin/env bash
# Regenerates the renderer pictures of docs/: the default scene displaced vs
# POM side by side, and one thumbnail per mode. Needs a build (build/) and
# oiiotool (Debian: openimageio-tools) for the mosaics.
#   docs/images/make_renderer_images.sh [build-dir]
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${1:-$root/build}/src/apps/subdisp/subdisp
scene=$root/models/default_scene.json
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" render --scene "$scene" --mode displaced --out "$tmp/displaced.png"
"$bin" render --scene "$scene" --mode parallax --parallax pom --out "$tmp/pom.png"
oiiotool "$tmp/displaced.png" --resize 800x450 "$tmp/pom.png" --resize 800x450 --mosaic 2x1 \
  -o "$root/docs/images/default_displaced_vs_pom.png"
for m in displaced normal flat normals uv rates; do
  "$bin" render --scene "$scene" --mode "$m" --size 640x360 --out "$tmp/m_$m.png"
done
for p in offset steep pom; do
  "$bin" render --scene "$scene" --mode parallax --parallax "$p" --size 640x360 --out "$tmp/m_$p.png"
done
"$bin" render --scene "$scene" --mode flat --wireframe --size 640x360 --out "$tmp/m_wire.png"
args=()
for m in displaced pom steep offset normal flat normals uv rates; do args+=("$tmp/m_$m.png" --resize 426x240); done
oiiotool "${args[@]}" --mosaic 3x3 -o "$root/docs/images/default_modes.png"
echo "wrote docs/images/default_displaced_vs_pom.png docs/images/default_modes.png"
