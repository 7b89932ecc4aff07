#!/usr/bin/env bash
# subdisp-view, interactive, under the caller's Xvfb: an idle window draws
# nothing. Two runs on the same mesh, idle 1 s and 5 s before Q: the drawn
# frames differ by at most 3 (a redraw every 0.5 s drew 8 more), and the
# longer run's stats count its skipped idle wake-ups.
set -eu
view=$1; mesh=$2; out=$3
command -v xdotool >/dev/null || { echo "xdotool not installed"; exit 1; }
rm -rf "$out"; mkdir -p "$out"
run() {  # $1 = seconds idle, $2 = name
    "$view" --mesh "$mesh" --size 320x180 --tolerance 8 --stats "$out/$2.json" >/dev/null 2>"$out/$2.err" &
    local pid=$! win=
    for i in $(seq 300); do
        win=$(xdotool search --name '^subdisp-view' 2>/dev/null | head -n 1 || true)
        [ -n "$win" ] && break
        sleep 0.1
    done
    [ -n "$win" ] || { echo "no viewer window"; kill $pid; exit 1; }
    sleep 2  # its first frames and tessellation
    sleep "$1"
    # Q until it closes (a window id found may be gone by the time it is
    # used: X BadWindow; the search is repeated).
    for i in $(seq 20); do
        kill -0 $pid 2>/dev/null || break
        win=$(xdotool search --onlyvisible --name '^subdisp-view' 2>/dev/null | head -n 1 || true)
        [ -n "$win" ] && xdotool key --window "$win" q 2>/dev/null || true
        for j in $(seq 10); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done
    done
    if kill -0 $pid 2>/dev/null; then echo "q did not close the viewer"; kill $pid; exit 1; fi
    wait $pid || { echo "the viewer failed"; cat "$out/$2.err"; exit 1; }
}
run 1 short
run 5 long
/usr/bin/python3 - "$out" <<'PY'
import json, os, sys
s, l = (json.load(open(os.path.join(sys.argv[1], n + ".json"))) for n in ("short", "long"))
print("frames drawn: idle 1 s", s["frames"], "idle 5 s", l["frames"], "; idle wake-ups skipped", s["idle_frames_skipped"], l["idle_frames_skipped"])
assert l["frames"] - s["frames"] <= 3, (s["frames"], l["frames"])
assert l["idle_frames_skipped"] >= 4, l["idle_frames_skipped"]
PY
