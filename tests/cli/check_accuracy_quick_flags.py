#!/usr/bin/env python3
"""accuracy --quick keeps what is given explicitly: --size beyond its 320x180
cap (it was capped silently), and --max-vertices above its 2e5 cap, which
the rows of the uniform sweep show (quick: L7 of the cube plate, 99,201
vertices, is the last; --max-vertices 4e5 takes L8, 395,009)."""
import json, subprocess, sys, pathlib

binary, scene, out = sys.argv[1:4]
def run(extra, sub):
    subprocess.run([binary, "accuracy", "--scene", scene, "--quick", "--tolerances", "1", "--hausdorff-samples", "0",
                    "--far-max-vertices", "2000", "--out", str(pathlib.Path(out) / sub)] + extra,
                   check=True, stdout=subprocess.DEVNULL)
    return json.loads((pathlib.Path(out) / sub / "results.json").read_text())["rows"]

rows = run(["--size", "480x270", "--max-vertices", "3000"], "size")
sizes = {tuple(r["camera"]["size"]) for r in rows}
assert sizes == {(480, 270)}, sizes
quick = run(["--size", "64x36"], "default")
given = run(["--size", "64x36", "--max-vertices", "4e5"], "given")
most = lambda rs: max(r["vertices"] for r in rs if r["method"] == "uniform")
print("uniform at most:", most(quick), "(quick)", most(given), "(--max-vertices 4e5)")
assert most(quick) <= 2e5 and most(given) > 2e5, (most(quick), most(given))
print("ok")
