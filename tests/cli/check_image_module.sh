#!/usr/bin/env bash
# check_image_module.sh SUBDISP MODELS OUTDIR
# OpenImageIO lives in libsubdisp_image.so, opened at the first image read
# (src/core/image_codec.h): a run that reads no image must not load it, and a
# run that reads one must. The dynamic loader's own log (LD_DEBUG=files)
# lists every library a process opens, so the check is independent of
# subdisp's code.
set -u
cli=$1; models=$2; out=$3
mkdir -p "$out"
status=0
log=$(mktemp)
trap 'rm -f "$log"' EXIT
LD_DEBUG=files "$cli" tessellate --mesh "$models/opensubdiv/catmark_cube.obj" --uniform 2 --no-measure \
  --out "$out/module_cube.ply" >/dev/null 2>"$log" || { echo "tessellate without images failed"; cat "$log"; exit 1; }
if grep -q "libOpenImageIO" "$log"; then echo "OpenImageIO was loaded by a run that reads no image"; status=1; fi
if grep -q "libsubdisp_image" "$log"; then echo "the image module was loaded by a run that reads no image"; status=1; fi
LD_DEBUG=files "$cli" tessellate --mesh "$models/opensubdiv/catmark_cube.obj" --uniform 2 --no-measure \
  --height "$models/textures/rocks011/Rocks011_1K-JPG_Displacement.jpg" --height-scale 0.05 \
  --out "$out/module_cube_height.ply" >/dev/null 2>"$log" || { echo "tessellate with a height map failed"; cat "$log"; exit 1; }
grep -q "file=.*libsubdisp_image\.so" "$log" || { echo "the image module was not loaded for a height map"; status=1; }
grep -q "file=.*libOpenImageIO" "$log" || { echo "OpenImageIO was not loaded for a height map"; status=1; }
[ $status -eq 0 ] && echo "image module loaded only where an image is read"
exit $status
