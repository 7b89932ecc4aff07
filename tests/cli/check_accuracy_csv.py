#!/usr/bin/python3
"""check_accuracy_csv.py SUBDISP SUITE OUTDIR: scene and view names holding a
comma and a quote come back from results.csv unchanged (RFC 4180 quoting),
every row with the header's column count, and results.json agrees."""
import csv
import json
import subprocess
import sys

subdisp, suite, out = sys.argv[1:4]
subprocess.run([subdisp, "accuracy", "--suite", suite, "--out", out, "--reps", "1", "--hausdorff-samples", "0",
                "--tolerances", "8", "--dicing", "4", "--max-vertices", "5000", "--far-max-vertices", "5000",
                "--reference-vertices", "5000", "--size", "160x90"], check=True, stdout=subprocess.DEVNULL)
with open(f"{out}/results.csv", newline="") as f:
    rows = list(csv.reader(f))
header, body = rows[0], rows[1:]
assert len(header) == 19, header
assert len(body) >= 4, f"only {len(body)} rows"
for r in body:
    assert len(r) == len(header), f"row with {len(r)} fields: {r}"
    assert r[0] == "a,b" and r[1] == 'x,"y', f"names came back as {r[0]!r}, {r[1]!r}"
with open(f"{out}/results.json") as f:
    js = json.load(f)["rows"]
assert len(js) == len(body) and all(j["scene"] == "a,b" and j["view"] == 'x,"y' for j in js)
print(f"{len(body)} rows, names quoted and read back")
