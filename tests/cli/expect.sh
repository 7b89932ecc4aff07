#!/usr/bin/env bash
# expect.sh RC REGEX -- command...  Runs the command; passes when it exits with
# RC, was not killed by a signal, and (for RC != 0) wrote exactly one line to
# stderr that matches REGEX (for RC == 0, REGEX must match stdout+stderr).
set -u
want_rc=$1; regex=$2; shift 2
[ "$1" = "--" ] && shift
err=$(mktemp); outf=$(mktemp)
"$@" >"$outf" 2>"$err"; rc=$?
status=0
if [ "$rc" -ne "$want_rc" ]; then echo "exit code $rc, expected $want_rc"; status=1; fi
if [ "$rc" -ge 128 ]; then echo "killed by signal $((rc-128))"; status=1; fi
if [ "$want_rc" -ne 0 ]; then
  lines=$(grep -vc '^subdisp: warning:' "$err" || true)
  if [ "$lines" -ne 1 ]; then echo "expected exactly one error line on stderr, got $lines:"; status=1; fi
  grep -v '^subdisp: warning:' "$err" | grep -qE -- "$regex" || { echo "stderr does not match /$regex/"; status=1; }
else
  cat "$outf" "$err" | grep -qE -- "$regex" || { echo "output does not match /$regex/"; status=1; }
fi
if [ $status -ne 0 ]; then echo "--- stdout"; head -20 "$outf"; echo "--- stderr"; head -20 "$err"; fi
rm -f "$err" "$outf"
exit $status
