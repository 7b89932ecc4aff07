#!/usr/bin/env bash
# subdisp silhouette into a directory that holds an earlier run's pictures of
# other views: they are left in place, and stderr names them (the report
# lists this run's views only). A fresh directory gives no such warning.
set -eu
bin=$1; scene=$2; out=$3
rm -rf "$out"; mkdir -p "$out"
run() {  # $1 = views, $2 = stderr file
    "$bin" silhouette --scene "$scene" --size 64x36 --views "$1" --no-extra-views --methods normal \
        --reference-factor 2 --out "$out/s" 2>"$2" >/dev/null
}
run 3 "$out/first.err"
if grep -q "from an earlier run" "$out/first.err"; then echo "fresh directory warned:"; cat "$out/first.err"; exit 1; fi
run 2 "$out/second.err"
want="subdisp: warning: $out/s: 2 side-by-side pictures from an earlier run, not in this report (side_by_side_turn120.png, side_by_side_turn240.png)"
if ! grep -qxF "$want" "$out/second.err"; then echo "expected: $want"; echo "stderr was:"; cat "$out/second.err"; exit 1; fi
for f in turn000 turn120 turn180 turn240; do
    [ -s "$out/s/side_by_side_$f.png" ] || { echo "missing side_by_side_$f.png"; exit 1; }
done
/usr/bin/python3 - "$out/s/report.json" <<'PY'
import json, sys
views = [v["view"] for v in json.load(open(sys.argv[1]))["views"]]
assert views == ["turn000", "turn180"], views
PY
echo "stale pictures named, report holds this run's views"
