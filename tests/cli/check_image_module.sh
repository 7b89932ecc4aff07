#!/usr/bin/env bash
# check_image_module.sh SUBDISP MODELS OUTDIR MODULE
# OpenImageIO lives in libsubdisp_image.so, opened at the first image read
# (src/core/image_codec.h): a run that reads no image must not load it, and a
# run that reads one must; an executable copied elsewhere with the module
# beside it loads that copy (not the build tree's). The dynamic loader's own
# log (LD_DEBUG=files) lists every library a process opens, so the check is
# independent of subdisp's code.
set -u
cli=$1; models=$2; out=$3; module=$4
mkdir -p "$out"
status=0
log=$(mktemp)
copy=$(mktemp -d)
trap 'rm -rf "$log" "$copy"' EXIT
height="$models/textures/rocks011/Rocks011_1K-JPG_Displacement.jpg"
LD_DEBUG=files "$cli" tessellate --mesh "$models/opensubdiv/catmark_cube.obj" --uniform 2 --no-measure \
  --out "$out/module_cube.ply" >/dev/null 2>"$log" || { echo "tessellate without images failed"; cat "$log"; exit 1; }
if grep -q "libOpenImageIO" "$log"; then echo "OpenImageIO was loaded by a run that reads no image"; status=1; fi
if grep -q "libsubdisp_image" "$log"; then echo "the image module was loaded by a run that reads no image"; status=1; fi
LD_DEBUG=files "$cli" tessellate --mesh "$models/opensubdiv/catmark_cube.obj" --uniform 2 --no-measure \
  --height "$height" --height-scale 0.05 \
  --out "$out/module_cube_height.ply" >/dev/null 2>"$log" || { echo "tessellate with a height map failed"; cat "$log"; exit 1; }
grep -q "file=.*libsubdisp_image\.so" "$log" || { echo "the image module was not loaded for a height map"; status=1; }
grep -q "file=.*libOpenImageIO" "$log" || { echo "OpenImageIO was not loaded for a height map"; status=1; }
cp "$cli" "$copy/subdisp" && cp "$module" "$copy/libsubdisp_image.so" || exit 1
env -u SUBDISP_IMAGE_MODULE LD_DEBUG=files "$copy/subdisp" tessellate --mesh "$models/opensubdiv/catmark_cube.obj" \
  --uniform 2 --no-measure --height "$height" --height-scale 0.05 --out "$out/module_copy.ply" >/dev/null 2>"$log" ||
  { echo "a copied executable with the module beside it failed"; cat "$log"; exit 1; }
grep -q "file=$copy/libsubdisp_image\.so" "$log" || { echo "the copied executable did not load the module beside it:"; grep "file=.*libsubdisp_image" "$log"; status=1; }
[ $status -eq 0 ] && echo "image module loaded only where an image is read, and beside a copied executable"
exit $status
