#!/usr/bin/env bash
# The main job on the bundled default scene; everything lands in out/.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${SUBDISP_BUILD:-build}/src/apps/subdisp/subdisp"
mkdir -p out
"$BIN" tessellate --mesh models/opensubdiv/catmark_torus.obj --uniform 4 --out out/torus.ply --stats out/torus_stats.json
echo "subdisp: wrote out/torus.ply and out/torus_stats.json"
