#!/usr/bin/env python3
"""accuracy: a suite view's 'fov' applies to framed views too (it was read
only for views with an eye, and 40 degrees replaced the scene's). Reads
the camera results.json records for each row."""
import json, subprocess, sys, pathlib

binary, suite, out = sys.argv[1:4]
subprocess.run([binary, "accuracy", "--suite", suite, "--quick", "--hausdorff-samples", "0",
                "--max-vertices", "2000", "--far-max-vertices", "2000", "--out", out],
               check=True, stdout=subprocess.DEVNULL)
rows = json.loads((pathlib.Path(out) / "results.json").read_text())["rows"]
fov = {}
for r in rows:
    if r["method"] == "adaptive":
        fov.setdefault(r["view"], set()).add(r["camera"]["fov"])
print(fov)
assert fov.get("narrow") == {20} and fov.get("wide") == {80}, fov
print("ok")
