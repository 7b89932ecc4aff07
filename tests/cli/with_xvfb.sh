#!/usr/bin/env bash
# with_xvfb.sh command...  Runs the command with DISPLAY on a private Xvfb
# server (the first free display from :91), and stops that server after.
set -u
command -v Xvfb >/dev/null || { echo "Xvfb not installed"; exit 1; }
for n in $(seq 91 120); do
  [ -e "/tmp/.X$n-lock" ] || [ -e "/tmp/.X11-unix/X$n" ] || break
done
Xvfb ":$n" -screen 0 320x240x24 -nolisten tcp >/dev/null 2>&1 &
xpid=$!
for i in $(seq 50); do [ -e "/tmp/.X11-unix/X$n" ] && break; sleep 0.1; done
DISPLAY=":$n" "$@"; rc=$?
kill "$xpid" 2>/dev/null; wait "$xpid" 2>/dev/null
exit $rc
