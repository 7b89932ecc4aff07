#!/usr/bin/env bash
# with_xvfb.sh command...  Runs the command with DISPLAY on a private Xvfb
# server and stops that server after. Xvfb picks a free display itself
# (-displayfd: it takes the display's lock file or tries the next one, so
# two of these started at once, as ctest -j does, never share a server) and
# says which on a file descriptor; up to 30 s for it on a loaded machine.
set -u
command -v Xvfb >/dev/null || { echo "Xvfb not installed"; exit 1; }
fd_file=$(mktemp)
trap 'rm -f "$fd_file"' EXIT
# A server exiting as this one starts can take the display number it just
# gave up and then remove its socket, leaving this display unreachable
# ("Failed to open display :0", twice in CI with two tests started
# together): the socket is checked again half a second on, and the server
# started afresh (up to 3 times) where it is gone.
for attempt in 1 2 3; do
  : >"$fd_file"
  Xvfb -displayfd 3 -screen 0 320x240x24 -nolisten tcp 3>"$fd_file" >/dev/null 2>&1 &
  xpid=$!
  n=
  for i in $(seq 300); do
    n=$(head -n 1 "$fd_file" 2>/dev/null)
    [ -n "$n" ] && [ -e "/tmp/.X11-unix/X$n" ] && break
    kill -0 "$xpid" 2>/dev/null || break
    n=
    sleep 0.1
  done
  [ -z "$n" ] && break
  sleep 0.5
  [ -e "/tmp/.X11-unix/X$n" ] && kill -0 "$xpid" 2>/dev/null && break
  kill "$xpid" 2>/dev/null; wait "$xpid" 2>/dev/null
  n=
done
if [ -z "$n" ]; then
  echo "with_xvfb.sh: Xvfb did not start a display in 30 s"
  kill "$xpid" 2>/dev/null
  exit 1
fi
DISPLAY=":$n" "$@"; rc=$?
kill "$xpid" 2>/dev/null; wait "$xpid" 2>/dev/null
exit $rc
