#!/usr/bin/env bash
# subdisp silhouette --msaa beyond the driver's most: the report gives the
# samples rendered with, and stderr says so once, as render does (the report
# said 16 where llvmpipe rendered 4).
set -eu
bin=$1; scene=$2; out=$3
rm -rf "$out"; mkdir -p "$out"
"$bin" silhouette --scene "$scene" --size 64x36 --views 2 --no-extra-views --methods normal --msaa 64 \
    --reference-factor 2 --out "$out/s" 2>"$out/stderr" >/dev/null
/usr/bin/python3 - "$out" <<'PY'
import json, re, sys, os
out = sys.argv[1]
msaa = json.load(open(os.path.join(out, "s", "report.json")))["msaa"]
warnings = [l for l in open(os.path.join(out, "stderr")) if "this GL driver does at most" in l]
assert 1 <= msaa <= 64, msaa
if msaa < 64:
    assert len(warnings) == 1, warnings
    m = re.search(r"at most (\d+) samples; rendered with (\d+)", warnings[0])
    assert m and int(m.group(1)) == msaa and int(m.group(2)) == msaa, (warnings, msaa)
else:
    assert not warnings, warnings
print("silhouette msaa ok:", msaa)
PY
