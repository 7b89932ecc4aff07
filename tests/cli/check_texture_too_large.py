#!/usr/bin/env python3
"""render with an albedo wider than the GL driver's largest texture: one
error line naming the file, the size and the limit, exit code 1 (GL said
only GL_INVALID_VALUE)."""
import json, pathlib, re, subprocess, sys
from PIL import Image

binary, mesh, out = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3])
out.mkdir(parents=True, exist_ok=True)
Image.new("RGB", (20000, 4), (128, 128, 128)).save(out / "wide.png")
(out / "wide.json").write_text(json.dumps({"mesh": mesh, "material": {"albedo": str(out / "wide.png")}}))
p = subprocess.run([binary, "render", "--scene", str(out / "wide.json"), "--size", "32x18", "--out", str(out / "x.png")],
                   capture_output=True, text=True)
lines = [l for l in p.stderr.splitlines() if not l.startswith("subdisp: warning:")]
print(p.returncode, lines)
assert p.returncode == 1, p.returncode
assert len(lines) == 1, lines
assert re.search(r"wide\.png: image is 20000x4, larger than this GL driver's largest texture, \d+ on a side "
                 r"\(material\.albedo\)$", lines[0]), lines[0]
print("ok")
