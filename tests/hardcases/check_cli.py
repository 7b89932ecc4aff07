#!/usr/bin/python3
"""One hard case through `subdisp tessellate`, every way a user can run it.

    check_cli.py SUBDISP HARDDIR mesh|texture|view NAME

Mesh cases run uniform (--uniform 2) without --height and adaptive with it
(see below for why not all four combinations). A run passes when
  * it was not killed by a signal;
  * exit 1 is expected: exactly one stderr line that is not a warning, and it
    matches the manifest's regex (which names the file);
  * exit 0 is expected: stderr holds nothing but "subdisp: warning:" lines,
    the stats JSON says finite, the face counts add up, and the boundary is
    where the control mesh predicts it: uniform rate 4 gives exactly
    4 * open_edges boundary edges -- checked once more on the written PLY by
    welding vertices on the exact bits of their positions -- and adaptive
    output is watertight exactly when the input is closed.
"""
import collections
import json
import math
import os
import re
import struct
import subprocess
import sys
import tempfile

BIN, HARD, KIND, NAME = sys.argv[1:5]
M = json.load(open(os.path.join(HARD, "manifest.json")))
failures = []


def path(f):
    return f if f.startswith("/") else os.path.join(HARD, f)


def entry(section, name):
    return next(c for c in M[section] if c["name"] == name)


def ply_boundary_edges(fn):
    """Boundary edges of a written PLY, welded by position (x y z bits) and
    by its pos_id property; vertices that share a pos_id must share their
    position bits."""
    data = open(fn, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode()
    nv = int(header.split("element vertex ")[1].split()[0])
    nf = int(header.split("element face ")[1].split()[0])
    props = [l.split()[1:] for l in header.splitlines() if l.startswith("property ") and "list" not in l]
    fmt = "<" + "".join({"double": "d", "float": "f", "int": "i", "uint": "I", "uchar": "B"}[t] for t, _ in props)
    pos_field = [n for _, n in props].index("pos_id")
    size = struct.calcsize(fmt)
    ids, vid, pid, xyz_of = {}, [], [], {}
    off = end
    for i in range(nv):
        v = struct.unpack_from(fmt, data, off)
        off += size
        if not all(math.isfinite(x) for x in v):
            failures.append("%s: vertex %d not finite" % (fn, i))
        xyz = data[off - size:off - size + 24]  # x, y, z doubles
        vid.append(ids.setdefault(xyz, len(ids)))
        pid.append(v[pos_field])
        if xyz_of.setdefault(v[pos_field], xyz) != xyz:
            failures.append("%s: vertex %d has pos_id %d and another position" % (fn, i, v[pos_field]))
    counts = []
    for weld in (vid, pid):
        uses = collections.Counter()
        o = off
        for t in range(nf):
            cnt, a, b, c = struct.unpack_from("<Biii", data, o)
            o += 13
            tri = [weld[a], weld[b], weld[c]]
            for k in range(3):
                p, q = tri[k], tri[(k + 1) % 3]
                if p != q:
                    uses[(min(p, q), max(p, q))] += 1
        counts.append(sum(1 for u in uses.values() if u == 1))
    return counts


def run(label, args, expect, regex=None, check=None):
    with tempfile.TemporaryDirectory() as tmp:
        stats = os.path.join(tmp, "s.json")
        cmd = [BIN, "tessellate"] + args + ["--stats", stats]
        if check:
            cmd += ["--out", os.path.join(tmp, "o.ply")]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=240)
        where = "%s [%s]" % (NAME, label)
        if p.returncode < 0 or p.returncode >= 128:
            failures.append("%s: killed by signal %d\n  %s" % (where, abs(p.returncode) % 128, " ".join(cmd)))
            return
        lines = [l for l in p.stderr.splitlines() if not l.startswith("subdisp: warning: ")]
        if expect == "error":
            if p.returncode != 1:
                failures.append("%s: exit %d, expected 1\n  %s" % (where, p.returncode, " ".join(cmd)))
            if len(lines) != 1:
                failures.append("%s: %d error lines on stderr, expected 1: %r" % (where, len(lines), lines))
            elif not re.search(regex, lines[0]):
                failures.append("%s: stderr %r does not match /%s/" % (where, lines[0], regex))
            return
        if p.returncode != 0:
            failures.append("%s: exit %d\n  %s\n  %s" % (where, p.returncode, " ".join(cmd), p.stderr.strip()))
            return
        if lines:
            failures.append("%s: unexpected stderr output %r" % (where, lines))
        s = json.load(open(stats))
        if s["finite"] is not True:
            failures.append("%s: output not finite" % where)
        if s["mode"] == "adaptive":
            # Patches with a limit surface are visible or culled; all are when
            # every control face has a limit.
            seen = s["faces_visible"] + s["faces_culled"]
            if seen > s["patches"] or (check and check.get("limit") and seen != s["patches"]):
                failures.append("%s: %d visible + %d culled, %d patches" % (where, s["faces_visible"],
                                                                           s["faces_culled"], s["patches"]))
        for k in ("max_error_px", "mean_error_px", "p99_error_px"):
            if k in s and not (isinstance(s[k], (int, float)) and math.isfinite(s[k])):
                failures.append("%s: %s = %r" % (where, k, s[k]))
        if not check:
            return
        if "faces" in check and s["base_faces"] != check["faces"]:
            failures.append("%s: %d base faces, the file has %d" % (where, s["base_faces"], check["faces"]))
        if "boundary" in check and s["boundary_edges"] != check["boundary"]:
            failures.append("%s: %d boundary edges, expected %d" % (where, s["boundary_edges"], check["boundary"]))
        if "closed" in check and s["watertight"] != check["closed"]:
            failures.append("%s: watertight = %s, expected %s" % (where, s["watertight"], check["closed"]))
        if os.path.exists(os.path.join(tmp, "o.ply")):
            by_pos, by_id = ply_boundary_edges(os.path.join(tmp, "o.ply"))
            if by_id != s["boundary_edges"]:
                failures.append("%s: written PLY has %d boundary edges by pos_id, the stats %d" % (where, by_id,
                                                                                                 s["boundary_edges"]))
            if check.get("ply") and by_pos != check["boundary"]:
                failures.append("%s: written PLY has %d boundary edges by position, expected %d" % (where, by_pos,
                                                                                                    check["boundary"]))


# Every run starts a process that loads ~260 shared libraries (0.6 s), so
# each case runs the fewest invocations that still cover both modes and both
# height states across the suite: mesh cases run uniform without --height and
# adaptive with it (without, when the mesh has no UVs); rejected inputs run
# once per way they can fail. The library tests (test_hardcases) do the
# exhaustive matrix in-process.
SMALL = ["--size", "160x120", "--max-rate", "8", "--tolerance", "2", "--no-measure"]


def height_args(c):
    h = c["height"]
    return ["--height", path(h["map"]), "--height-scale", repr(h["scale"]), "--midlevel", repr(h["midlevel"])]


def adaptive_args(c):
    # Loop meshes stay on their control faces (the patch-level path for Loop
    # meshes has its own test, hard.cli.loop_adaptive_patches).
    return ["--patch-level", "0"] if c["scheme"] == "loop" else []


if KIND == "mesh":
    c = entry("meshes", NAME)
    base = ["--mesh", path(c["file"]), "--scheme", c["scheme"]] + SMALL
    # Rate 4 (self-edges fold shut and add none, see hard_support.h);
    # welding the PLY by position is meaningful without coincident control
    # vertices. The adaptive path's patch-level refinement splits each
    # self-edge into two edges with the same two ends, which are not welded
    # (docs/hard_cases.md): closed only without self-edges.
    weldable = not c["coincident"]
    uniform = {"faces": c["faces"], "boundary": 4 * c["open_edges"], "ply": weldable}
    adaptive = {"faces": c["faces"], "limit": c["limit_faces"] == c["faces"]}
    if c["self_edges"] == 0:
        adaptive["closed"] = c["open_edges"] == 0
    if c["expect"] == "error":
        run("uniform 2", base + ["--uniform", "2"], "error", c["error"])
    else:
        run("uniform 2", base + ["--uniform", "2"], "ok", None, uniform)
        if "height_error" in c:
            run("uniform 2 height", base + height_args(c) + ["--uniform", "2"], "error", c["height_error"])
            run("adaptive height", base + height_args(c), "error", c["height_error"])
            run("adaptive", base + adaptive_args(c), "ok", None, adaptive)
        else:
            ha = height_args(c) if "height" in c else []
            run("adaptive" + (" height" if ha else ""), base + ha + adaptive_args(c), "ok", None, adaptive)
elif KIND == "texture":
    t = entry("textures", NAME)
    mesh = entry("meshes", "pole5")
    base = ["--mesh", path(mesh["file"]), "--height", path(t["file"]), "--height-scale", "0.1", "--midlevel", "0.5"] + SMALL
    run("uniform 1", base + ["--uniform", "1"], t["expect"], t.get("error"), {"boundary": 0, "ply": True})
    if t["expect"] == "ok":
        run("adaptive", base, "ok", None, {"closed": True, "limit": True})
elif KIND == "view":
    v = entry("views", NAME)
    c = entry("meshes", v["mesh"])
    cam = ["--eye", ",".join(map(repr, v["eye"])), "--target", ",".join(map(repr, v["target"])),
           "--up", ",".join(map(repr, v["up"])), "--fov", repr(v["fov"])]
    base = ["--mesh", path(c["file"])] + height_args(c) + SMALL + cam
    if v["expect"] == "error":
        run("adaptive", base, "error", "^subdisp: " + v["error"])
    else:
        run("uniform 1", base + ["--uniform", "1"], "ok", None, {"boundary": 2 * c["open_edges"]})
        run("adaptive drop", base + ["--cull", "drop"], "ok", None, {"limit": True})
else:
    sys.exit("unknown kind " + KIND)

for f in failures:
    print("FAIL " + f)
if failures:
    sys.exit(1)
print("ok: %s %s" % (KIND, NAME))
