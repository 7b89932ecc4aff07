#!/usr/bin/env bash
# subdisp-view, interactive (no --frames), under the caller's Xvfb: key taps
# sent in one burst (xdotool, 1 ms apart: all within one frame) each count.
# B four times cycles none -> split -> ab -> none -> split; then Q closes.
# (Dear ImGui 1.86 sees one edge per key per frame: three of the taps were
# lost, and a quick Q was ignored.)
set -eu
view=$1; mesh=$2; out=$3
command -v xdotool >/dev/null || { echo "xdotool not installed"; exit 1; }
rm -rf "$out"; mkdir -p "$out"
"$view" --mesh "$mesh" --size 320x180 --tolerance 8 --stats "$out/stats.json" >"$out/stdout" 2>"$out/stderr" &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
win=
for i in $(seq 300); do
    win=$(xdotool search --name '^subdisp-view' 2>/dev/null | head -n 1 || true)
    [ -n "$win" ] && break
    kill -0 $pid 2>/dev/null || { echo "the viewer exited early"; cat "$out/stderr"; exit 1; }
    sleep 0.1
done
[ -n "$win" ] || { echo "no viewer window"; exit 1; }
sleep 2  # (its first frames)
# Sent once: a send that fails (a window id found may be gone by the time
# it is used: X BadWindow) delivers nothing, and the search is repeated.
sent=
for i in $(seq 20); do
    win=$(xdotool search --onlyvisible --name '^subdisp-view' 2>/dev/null | head -n 1 || true)
    if [ -n "$win" ] && xdotool key --window "$win" --delay 1 b b b b q 2>/dev/null; then sent=1; break; fi
    sleep 0.5
done
[ -n "$sent" ] || { echo "could not send the keys"; exit 1; }
for i in $(seq 300); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done
if kill -0 $pid 2>/dev/null; then echo "q did not close the viewer"; exit 1; fi
wait $pid || { echo "the viewer failed"; cat "$out/stderr"; exit 1; }
trap - EXIT
/usr/bin/python3 -c "
import json, sys; j = json.load(open(sys.argv[1])); assert j['compare'] == 'split', j['compare']" "$out/stats.json"
echo "four taps of B in one burst: split; q closed the viewer"
