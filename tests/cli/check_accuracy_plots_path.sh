#!/usr/bin/env bash
# accuracy --plots with an output folder whose name holds a quote and a
# command: the plots are written into that folder and nothing is run (the
# plot command went through a shell, and this name ran `touch`).
set -eu
bin=$1; scene=$2; base=$3
rm -rf "$base"; mkdir -p "$base"
out="$base/q'; touch $base/INJECTED; echo '"
"$bin" accuracy --scene "$scene" --quick --hausdorff-samples 0 --max-vertices 2000 --far-max-vertices 2000 --plots --out "$out" >/dev/null 2>&1 || { echo "accuracy failed"; exit 1; }
[ ! -e "$base/INJECTED" ] || { echo "the output path ran a command"; exit 1; }
for f in results.csv error_vs_vertices.png; do
  [ -s "$out/$f" ] || { echo "missing $out/$f"; exit 1; }
done
echo ok
