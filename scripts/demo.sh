#!/usr/bin/env bash
# The main job on the bundled default scene (models/default_scene.json); everything lands in out/:
#   out/default.ply, out/default_stats.json   the adaptive displaced tessellation at 1 px and its statistics
#   out/silhouette/                           displacement vs parallax vs reference: report.json/csv, pictures
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${SUBDISP_BUILD:-build}/src/apps/subdisp/subdisp"
mkdir -p out
"$BIN" tessellate --scene models/default_scene.json --tolerance 1 --out out/default.ply --stats out/default_stats.json
"$BIN" silhouette --scene models/default_scene.json --tolerance 1 --out out/silhouette "$@"
echo "subdisp: wrote out/default.ply, out/default_stats.json and out/silhouette/ (report.json, report.csv, side_by_side_*.png)"
